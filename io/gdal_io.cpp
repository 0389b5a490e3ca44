// Loads liblenswave_gdal.so on first use (see io/gdal_io.h for why).
#include "io/gdal_io.h"

#include <mutex>

#include "io/module_loader.h"

#ifndef LENSWAVE_GDAL_MODULE_BUILD_PATH
#define LENSWAVE_GDAL_MODULE_BUILD_PATH ""
#endif

namespace lw {

const GdalBackend& gdal_backend() {
  static std::mutex m;
  static const GdalBackend* backend = nullptr;
  std::lock_guard<std::mutex> lock(m);
  if (!backend) {
    using Entry = const GdalBackend* (*)();
    auto entry = reinterpret_cast<Entry>(load_module_entry("liblenswave_gdal.so", "LENSWAVE_GDAL_MODULE",
                                                           LENSWAVE_GDAL_MODULE_BUILD_PATH, "lenswave_gdal_backend",
                                                           "GDAL", "reading GDAL datasets or writing GeoTIFFs for GDAL"));
    backend = entry();
  }
  return *backend;
}

}  // namespace lw
