// A numpy array as the slice source of a store build (io/slice_source.h):
// rows are converted to float straight from the array's buffer, so a build
// from memory streams like a build from files. The array must outlive the
// source and stay unchanged while a build reads it (the GIL is released).
#pragma once
#include <pybind11/numpy.h>

#include <string>
#include <vector>

#include "io/slice_source.h"

namespace lw::py {

class ArraySliceSource : public SliceSource {
 public:
  // `array`: C-contiguous (S, H, W, C) of uint8, uint16, int16, float32 or
  // float64; `type` the pixel type the store records (half arrives as float32).
  ArraySliceSource(pybind11::array array, PixelType type, std::vector<std::string> channel_names);
  int count() const override { return slices_; }
  const SliceInfo& info() const override { return info_; }
  std::string name(int slice) const override;
  std::unique_ptr<RowReader> open(int slice) const override;

 private:
  pybind11::array array_;
  const char* data_ = nullptr;
  char kind_ = 'u';
  size_t item_size_ = 1;
  int slices_ = 0;
  SliceInfo info_;
};

// Channel names OpenImageIO gives a file of that many channels: Y, Y,A,
// R,G,B, R,G,B,A, then C0, C1, ...
std::vector<std::string> default_channel_names(int channels);

}  // namespace lw::py
