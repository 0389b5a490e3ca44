// The parts of the Python module `lenswave`, each adding its functions.
#pragma once
#include <pybind11/pybind11.h>

#include <string>

namespace lw::py {

// lenswave.open, lenswave.build and the Store class (store_binding.cpp).
void bind_store(pybind11::module_& m);
// lenswave.decompose and lenswave.reconstruct in memory (transform_binding.cpp).
void bind_transform(pybind11::module_& m);

// A str or os.PathLike as a file name.
std::string path_of(const pybind11::handle& p);

}  // namespace lw::py
