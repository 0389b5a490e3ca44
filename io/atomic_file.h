// Write-then-rename, so a failed or interrupted write never leaves a file
// that looks valid under the final name.
#pragma once
#include <functional>
#include <ostream>
#include <string>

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
};

// A stream file written through an AtomicFile: `write` fills the stream
// (binary mode); an open or stream error (a full disk) throws IoError and
// leaves nothing under `path`.
void write_stream_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

// The extension of `path` without the dot, lower case ("" when none).
std::string lower_extension(const std::string& path);

}  // namespace lw
