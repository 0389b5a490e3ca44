// The core's errors as io/'s: a WaveletError (and, where a block checks its
// own arguments with it, std::invalid_argument) becomes IoError naming the
// file the operation was about, so that the message reads "<file>: <reason>".
#pragma once
#include <stdexcept>
#include <string>
#include <utility>

#include "common/io_error.h"
#include "wavelet/error.h"

namespace lw {

// f(), its WaveletError and std::invalid_argument rethrown as IoError(name, reason).
template <class F>
auto with_source(const std::string& name, F&& f) -> decltype(f()) {
  try {
    return std::forward<F>(f)();
  } catch (const WaveletError& e) {
    throw IoError(name, e.reason());
  } catch (const std::invalid_argument& e) {
    throw IoError(name, e.what());
  }
}

// The same for WaveletError alone: std::invalid_argument passes through.
template <class F>
auto with_source_wavelet_errors(const std::string& name, F&& f) -> decltype(f()) {
  try {
    return std::forward<F>(f)();
  } catch (const WaveletError& e) {
    throw IoError(name, e.reason());
  }
}

}  // namespace lw
