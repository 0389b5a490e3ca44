// Lossless padding to the sizes a balanced transform needs (m * 2^L), and
// the crop back. The padding repeats the edge samples, so it adds no new
// detail at the seam and the original samples come back untouched.
#pragma once
#include <cstring>

#include "wavelet/plane.h"

namespace lw {

// dst (at least src's size) gets src in its top-left corner and edge copies
// to the right and below.
template <class T>
void pad_replicate(PlaneView<const T> src, PlaneView<T> dst) {
  for (int y = 0; y < dst.height; ++y) {
    const T* s = src.row(y < src.height ? y : src.height - 1);
    T* d = dst.row(y);
    std::memcpy(d, s, sizeof(T) * src.width);
    for (int x = src.width; x < dst.width; ++x) d[x] = s[src.width - 1];
  }
}

// The top-left width x height of src into dst.
template <class T>
void crop(PlaneView<const T> src, PlaneView<T> dst) {
  for (int y = 0; y < dst.height; ++y) std::memcpy(dst.row(y), src.row(y), sizeof(T) * dst.width);
}

}  // namespace lw
