// Rows in, rows out: the standard and nonstandard 2D decompositions
// (layouts.h) of an image that is never whole in memory, as
// StreamingDecomposer does for the balanced one. Fine rows are pushed top to
// bottom; each level keeps a ring of a few rows of its input, and every
// sample of the final transform goes to the sink once, at its place in the
// layout, as soon as it is final. The arithmetic is decompose()'s (the same
// line and row filters on the same samples), so the result is bit-identical.
//   standard:    each row gets its full L-level 1D transform as it arrives;
//                then L heightwise stages on all columns, each stage's
//                coarse rows feeding the next.
//   nonstandard: per level one widthwise step on the incoming row of the
//                current coarse square, then heightwise on its columns; the
//                coarse-coarse quarter feeds the next level.
// Memory: a ring of rows per level (the full width for standard).
#pragma once
#include <functional>
#include <memory>
#include <vector>

#include "wavelet/layouts.h"

namespace lw {

class LayoutStreamingDecomposer {
 public:
  // A run of `width` final samples of transform row y, from column x.
  using Sink = std::function<void(int y, int x, int width, const float* samples)>;

  // width x height: the (padded) size, divisible by 2^levels. `layout`:
  // kStandard or kNonstandard (balanced is StreamingDecomposer's). Throws
  // WaveletError for sizes the levels do not fit.
  LayoutStreamingDecomposer(const BalancedScheme& scheme, Layout layout, int width, int height, int levels,
                            Sink sink);
  ~LayoutStreamingDecomposer();

  // The next fine row, `width` samples. Rows 0 .. height-1 in order.
  void push_row(const float* row);
  // True once all rows were pushed (every sample has then been emitted).
  bool done() const;

 private:
  struct Stage;
  void push(size_t stage, const float* row);
  Layout layout_;
  int width_;
  std::vector<std::unique_ptr<Stage>> stages_;
  std::vector<LineKernel<float>> row_kernels_;  // standard: the row transform's, by level
  std::vector<float> line_, tmp_;
  Sink sink_;
};

}  // namespace lw
