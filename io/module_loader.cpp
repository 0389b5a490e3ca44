#include "io/module_loader.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <vector>

#include "common/io_error.h"

namespace lw {
namespace {

std::vector<std::string> candidates(const std::string& file, const char* env_var, const char* build_path) {
  std::vector<std::string> out;
  if (const char* env = std::getenv(env_var); env && *env) {
    out.push_back(env);  // an explicit choice is the only one tried
    return out;
  }
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    out.push_back((self.parent_path() / file).string());
    out.push_back((self.parent_path().parent_path() / "lib" / "lenswave" / file).string());
  }
  // The folder of the object holding this code, when that is a shared
  // library (a Python extension module, say) rather than the executable.
  Dl_info self_info{};
  if (dladdr(reinterpret_cast<void*>(&candidates), &self_info) && self_info.dli_fname) {
    const std::filesystem::path lib = std::filesystem::absolute(self_info.dli_fname, ec);
    if (!ec) out.push_back((lib.parent_path() / file).string());
  }
  if (build_path && *build_path) out.push_back(build_path);
  return out;
}

}  // namespace

void* load_module_entry(const std::string& file_name, const char* env_var, const char* build_path, const char* entry,
                        const std::string& what, const std::string& purpose) {
  std::string tried;
  for (const std::string& path : candidates(file_name, env_var, build_path)) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
      tried += (tried.empty() ? "" : ", ") + path;
      continue;
    }
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);  // never closed: the backend lives to exit
    if (!handle) {
      const char* e = dlerror();
      throw IoError(path, "cannot load the " + what + " module: " + (e ? e : "unknown error"));
    }
    void* sym = dlsym(handle, entry);
    if (!sym) throw IoError(path, "not a Lenswave " + what + " module (no " + std::string(entry) + ")");
    return sym;
  }
  throw IoError(file_name, purpose + " needs this module (" + what + "); not found in " +
                               (tried.empty() ? std::string("any location") : tried));
}

}  // namespace lw
