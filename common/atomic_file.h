// Write-then-rename, so a failed or interrupted write never leaves a file
// that looks valid under the final name. SIGINT, SIGTERM and SIGHUP remove
// the temporaries being written before the process ends.
#pragma once
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace lw {

class AtomicFile {
 public:
  explicit AtomicFile(const std::string& final_path);
  ~AtomicFile();  // removes the temporary unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // The temporary name to write to; same folder and extension as the target
  // (libraries pick the format from the extension).
  const std::string& temp_path() const { return temp_; }
  // Renames the temporary over the final path. Throws IoError.
  void commit();

 private:
  std::string final_, temp_;
  bool committed_ = false;
  int slot_ = -1;  // in the table the signal handler cleans up
};

// A stream file written through an AtomicFile: `write` fills the stream
// (binary mode); an open or stream error (a full disk) throws IoError and
// leaves nothing under `path`.
void write_stream_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

// Throws IoError when `output` names the same file as one of `inputs`
// (also through links): writing it would destroy the input it is made from.
void refuse_output_over_input(const std::string& output, const std::vector<std::string>& inputs);

// The extension of `path` without the dot, lower case ("" when none).
std::string lower_extension(const std::string& path);

}  // namespace lw
