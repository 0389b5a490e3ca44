// The Python module `lenswave`: stores (open, build, Store) and the
// in-memory transform (decompose, reconstruct). Thin glue like cli/: every
// computation is a call into io/ or wavelet/, made with the GIL released.
// Errors of io/ and wavelet/ are lenswave.Error (a RuntimeError) whose text
// is the command line's one-line message without "lenswave: <command>: ".
#include <pybind11/pybind11.h>

#include "common/io_error.h"
#include "python/bindings.h"
#include "wavelet/error.h"

#ifndef LENSWAVE_VERSION
#define LENSWAVE_VERSION "unknown"
#endif

PYBIND11_MODULE(lenswave, m) {
  m.doc() = "Lenswave: balanced wavelet transforms of large images, their stores and query windows.";
  m.attr("__version__") = LENSWAVE_VERSION;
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
