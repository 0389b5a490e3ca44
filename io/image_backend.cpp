// Loads liblenswave_oiio.so on first use (see io/image_backend.h for why).
#include "io/image_backend.h"

#include <mutex>

#include "io/module_loader.h"

#ifndef LENSWAVE_OIIO_MODULE_BUILD_PATH
#define LENSWAVE_OIIO_MODULE_BUILD_PATH ""
#endif

namespace lw {

const ImageBackend& image_backend() {
  // A failed load is retried on the next call (and fails the same way).
  static std::mutex m;
  static const ImageBackend* backend = nullptr;
  std::lock_guard<std::mutex> lock(m);
  if (!backend) {
    using Entry = const ImageBackend* (*)();
    auto entry = reinterpret_cast<Entry>(load_module_entry("liblenswave_oiio.so", "LENSWAVE_OIIO_MODULE",
                                                           LENSWAVE_OIIO_MODULE_BUILD_PATH, "lenswave_oiio_backend",
                                                           "OpenImageIO", "reading or writing images other than stores"));
    backend = entry();
  }
  return *backend;
}

}  // namespace lw
