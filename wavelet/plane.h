// Views of 2D sample arrays. Conventions shared by the whole core:
//  - a plane is row-major, `stride` samples between rows (stride >= width);
//  - x runs along a row (width), y down the rows (height);
//  - level 0 is full resolution; level k has (W >> k) x (H >> k) coarse samples;
//  - the balanced layout (Hasan et al. Figure 1) keeps, after L levels, the
//    level-L coarse image in the top-left corner; level k's heightwise
//    details ("k.1") fill rows [H>>k, H>>(k-1)) x columns [0, W>>(k-1)), its
//    widthwise details ("k.2") columns [W>>k, W>>(k-1)) x rows [0, H>>k).
#pragma once
#include <cstddef>

namespace lw {

template <class T>
struct PlaneView {
  T* data = nullptr;
  std::ptrdiff_t stride = 0;
  int width = 0, height = 0;

  T* row(int y) const { return data + static_cast<std::ptrdiff_t>(y) * stride; }
  T& at(int x, int y) const { return row(y)[x]; }
  // The sub-rectangle [x, x+w) x [y, y+h).
  PlaneView sub(int x, int y, int w, int h) const { return {row(y) + x, stride, w, h}; }
};

struct Rect {
  int x = 0, y = 0, width = 0, height = 0;
  bool operator==(const Rect& o) const {
    return x == o.x && y == o.y && width == o.width && height == o.height;
  }
};

}  // namespace lw
