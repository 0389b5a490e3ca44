// Rows in, rows out: the balanced 2D decomposition of an image that is never
// whole in memory (Hasan et al. section 5, Figure-1 layout). Fine rows are
// pushed top to bottom; each level keeps a few rows of its input in a ring,
// and every sample of the final transform is handed to the sink once, at its
// place in the layout, as soon as it is final. Memory: a few rows per level.
// The arithmetic is that of BalancedTransform2D, so the result is identical.
#pragma once
#include <functional>
#include <memory>
#include <vector>

#include "wavelet/line_kernels.h"

namespace lw {

class StreamingDecomposer {
 public:
  // A run of `width` final samples of transform row y, from column x.
  using Sink = std::function<void(int y, int x, int width, const float* samples)>;

  // width x height: the (padded) size, divisible by 2^levels.
  //
  // A band of a distributed build (pipeline/build_task.h) starts later: the
  // input is then the coarse image of level first_level - 1 (the full
  // width x height of that level), and its rows arrive from first_row on
  // (global row numbers; rows above are never pushed). Every output whose
  // filter taps all lie in the rows pushed is emitted, with its place in
  // the whole layout, and is exactly the whole-image value; the others
  // are not emitted. The defaults are the one-machine build.
  StreamingDecomposer(const BalancedScheme& scheme, int width, int height, int levels, Sink sink, int first_level = 1,
                      int first_row = 0);
  ~StreamingDecomposer();

  // The next fine row, `width` samples. Rows 0 .. height-1 in order.
  void push_row(const float* row);
  // True once all rows were pushed (every sample has then been emitted).
  bool done() const;

 private:
  struct Stage;
  void push(size_t level, const float* row);
  std::vector<std::unique_ptr<Stage>> stages_;
  Sink sink_;
};

}  // namespace lw
