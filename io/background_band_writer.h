// An ImageBandWriter whose writes run on a thread of their own: while band
// k is converted, compressed (PIZ/ZIP, deflate) and written, the caller
// reconstructs band k + 1, so that a reconstruct's wall time tends to the
// larger of the two rather than their sum. The file is byte for byte what
// ImageBandWriter writes; one band more is held (the copy being written),
// and a thread with a 1 MiB stack. Under an address-space limit (RLIMIT_AS)
// it writes on the caller's thread instead, as ImageBandWriter.
#pragma once
#include <pthread.h>

#include <exception>
#include <string>
#include <memory>
#include <string>
#include <vector>

#include "common/image.h"
#include "io/image_band_writer.h"

namespace lw {

class BackgroundBandWriter {
 public:
  // As ImageBandWriter's constructor (which runs here, on the caller's thread).
  BackgroundBandWriter(const std::string& path, int width, int height, std::vector<std::string> channel_names,
                       PixelType type, const GeoReference* geo = nullptr);
  ~BackgroundBandWriter();  // without commit(): waits for the write under way, removes the temporary
  BackgroundBandWriter(const BackgroundBandWriter&) = delete;
  BackgroundBandWriter& operator=(const BackgroundBandWriter&) = delete;

  // Copies the band and returns once the previous band is written. Throws
  // the IoError of the previous band's write, if it failed (an error shows
  // one band late, or at commit()).
  void write(const Image& band);
  // Waits for the last band, then ImageBandWriter::commit(). Throws IoError.
  void commit();

 private:
  void wait();  // for the write under way; rethrows its error
  static void* run(void* self);

  std::unique_ptr<ImageBandWriter> writer_;
  Image pending_;       // the band being written
  pthread_t thread_{};  // writing it, while running_
  bool running_ = false;
  bool background_ = true;    // false under an address-space limit: writes on the caller's thread
  std::exception_ptr error_;  // the last write's, until wait() throws it
};

}  // namespace lw
