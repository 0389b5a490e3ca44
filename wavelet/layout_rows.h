// Bands of rows of a level's approximation for the standard and nonstandard
// layouts (layouts.h), from any CoefficientSource, in memory that follows
// the band, not the image. Each output row needs, at each coarser level,
// only a window of rows (the filters are finite), so a band is the whole
// reconstruction restricted to those windows: the same kernels, the same
// order of steps and the same taps as reconstruct(plane, ..., layout), so
// the bands, stacked, are bit-identical to the whole level.
//
//   nonstandard: per level, the heightwise step on the current coarse
//     square (its two halves side by side: width-coarse and width-detail),
//     then the widthwise step on each of its rows: windows of rows at every
//     level, each as wide as that level.
//   standard: the heightwise steps of every level on columns [0, W >> K)
//     (a 1D multi-level inverse of each column, restricted to the rows the
//     band needs), then each band row's widthwise steps of every level.
//
// Cost per band of B rows: the rows the filters' margins add at each level
// are computed again by the next band (about m rows per level, m a few).
// For the nonstandard layout they shrink with the level, as for the
// balanced one (about 1 + 1.5 m / B of the whole work); the standard
// layout's heightwise steps are all as wide as the result, so its margins
// cost about (levels - K) m / B of its heightwise work more.
#pragma once
#include <vector>

#include "wavelet/layouts.h"
#include "wavelet/line_kernels.h"
#include "wavelet/roi.h"
#include "wavelet/scratch.h"

namespace lw {

template <class T>
class LayoutRowReconstructor {
 public:
  // Geometry of the transform: padded width x height, `levels` levels,
  // stored in `layout` (standard or nonstandard; WaveletError otherwise).
  LayoutRowReconstructor(const BalancedScheme& scheme, Layout layout, int width, int height, int levels);

  // Rows [y0, y0 + out.height) of the level-`level` approximation, its
  // first out.width columns (at most W >> level). Throws WaveletError for
  // rows or columns outside the level.
  void reconstruct(const CoefficientSource<T>& src, int level, int y0, PlaneView<T> out);

  // The transform rectangles that reconstruct(src, level, y0, {.., width,
  // rows}) reads, coarsest first.
  std::vector<Rect> footprint(int level, int y0, int rows, int width) const;

 private:
  struct Span {
    int lo, hi;
  };
  void check(int level, int y0, int rows, int width) const;
  std::vector<Span> plan(int level, int y0, int y1) const;  // rows needed at levels level..levels_
  void nonstandard(const CoefficientSource<T>& src, int level, int y0, PlaneView<T> out);
  void standard(const CoefficientSource<T>& src, int level, int y0, PlaneView<T> out);

  Layout layout_;
  int width_, height_, levels_;
  std::vector<LineKernel<T>> kernels_;  // odd levels, even levels
  const LineKernel<T>& kernel(int k) const { return kernels_[(k % 2 == 1) ? 0 : 1]; }
  UninitializedVector<T> cur_, top_, bottom_, half_, next_;
};

extern template class LayoutRowReconstructor<float>;
extern template class LayoutRowReconstructor<double>;

}  // namespace lw
