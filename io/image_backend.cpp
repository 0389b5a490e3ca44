// Loads liblenswave_oiio.so on first use (see io/image_backend.h for why).
#include "io/image_backend.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>

#include "common/io_error.h"

#ifndef LENSWAVE_OIIO_MODULE_BUILD_PATH
#define LENSWAVE_OIIO_MODULE_BUILD_PATH ""
#endif

namespace lw {
namespace {

constexpr const char* kModule = "liblenswave_oiio.so";

std::vector<std::string> candidates() {
  std::vector<std::string> out;
  if (const char* env = std::getenv("LENSWAVE_OIIO_MODULE"); env && *env) {
    out.push_back(env);  // an explicit choice is the only one tried
    return out;
  }
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    out.push_back((self.parent_path() / kModule).string());
    out.push_back((self.parent_path().parent_path() / "lib" / "lenswave" / kModule).string());
  }
  // The folder of the object holding this code, when that is a shared
  // library (a Python extension module, say) rather than the executable.
  Dl_info self_info{};
  if (dladdr(reinterpret_cast<void*>(&candidates), &self_info) && self_info.dli_fname) {
    const std::filesystem::path lib = std::filesystem::absolute(self_info.dli_fname, ec);
    if (!ec) out.push_back((lib.parent_path() / kModule).string());
  }
  if (*LENSWAVE_OIIO_MODULE_BUILD_PATH) out.push_back(LENSWAVE_OIIO_MODULE_BUILD_PATH);
  return out;
}

const ImageBackend* load() {
  std::string tried, last_error;
  for (const std::string& path : candidates()) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
      tried += (tried.empty() ? "" : ", ") + path;
      continue;
    }
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);  // never closed: the backend lives to exit
    if (!handle) {
      const char* e = dlerror();
      throw IoError(path, std::string("cannot load the OpenImageIO module: ") + (e ? e : "unknown error"));
    }
    using Entry = const ImageBackend* (*)();
    auto entry = reinterpret_cast<Entry>(dlsym(handle, "lenswave_oiio_backend"));
    if (!entry) throw IoError(path, "not a Lenswave OpenImageIO module (no lenswave_oiio_backend)");
    return entry();
  }
  throw IoError(kModule, "reading or writing images other than stores needs this module (OpenImageIO); not found in " +
                             (tried.empty() ? std::string("any location") : tried));
}

}  // namespace

const ImageBackend& image_backend() {
  // A failed load is retried on the next call (and fails the same way).
  static std::mutex m;
  static const ImageBackend* backend = nullptr;
  std::lock_guard<std::mutex> lock(m);
  if (!backend) backend = load();
  return *backend;
}

}  // namespace lw
