// The Python module `lenswave`: stores (open, build, Store) and the
// in-memory transform (decompose, reconstruct). Thin glue like cli/: every
// computation is a call into io/ or wavelet/, made with the GIL released.
// Errors of io/ and wavelet/ are lenswave.Error (a RuntimeError) whose text
// is the command line's one-line message without "lenswave: <command>: ".
#include <dlfcn.h>
#include <pybind11/pybind11.h>

#include <filesystem>

#include "common/io_error.h"
#include "python/bindings.h"
#include "wavelet/error.h"

#ifndef LENSWAVE_VERSION
#define LENSWAVE_VERSION "unknown"
#endif

namespace {

// The pure-Python submodules (lenswave.distributed) live in the folder
// `lenswave/` beside this extension (python/lenswave/ in the source tree,
// copied there by the build and the install). A `__path__` makes the
// extension a package whose submodules Python looks for there; the
// extension's own file wins over that folder when `lenswave` is imported
// (a folder without __init__.py is only a namespace candidate). Found with
// dladdr: __file__ is set only after the module's init returns.
std::string submodule_folder() {
  Dl_info info{};
  if (!dladdr(reinterpret_cast<void*>(&submodule_folder), &info) || !info.dli_fname) return {};
  return (std::filesystem::path(info.dli_fname).parent_path() / "lenswave").string();
}

}  // namespace

PYBIND11_MODULE(lenswave, m) {
  m.doc() = "Lenswave: balanced wavelet transforms of large images, their stores and query windows.";
  m.attr("__version__") = LENSWAVE_VERSION;
  pybind11::list path;
  if (const std::string folder = submodule_folder(); !folder.empty()) path.append(folder);
  m.attr("__path__") = path;
  static pybind11::exception<lw::IoError> error(m, "Error", PyExc_RuntimeError);
  pybind11::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const lw::IoError& e) {
      error(e.what());
    } catch (const lw::WaveletError& e) {
      error(e.what());
    }
  });
  lw::py::bind_store(m);
  lw::py::bind_transform(m);
}
