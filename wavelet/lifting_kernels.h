// The integer engine: applies a level's lifting factorization
// (lifting_scheme.h) to int32 lines (widthwise) and whole rows
// (heightwise), with the same interface as LineKernel<T>, so the 2D
// transform, the 3D transform and ROI reconstruction run through it
// unchanged. Weights are fixed point (2^-24), sums are int64 and each step
// rounds once, so forward and inverse compute identical values on any
// machine; a window's samples are bit-identical to the full result because
// both come from the same windowed inverse.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "wavelet/lifting_scheme.h"

namespace lw {

class IntegerLineKernel {
 public:
  static constexpr int kFracBits = 24;

  struct FixedTap {
    int offset;
    int64_t weight;  // round(w * 2^kFracBits)
  };
  struct FixedStep {
    int target;
    std::vector<FixedTap> taps;
    int reach_lo = 0, reach_hi = 0;  // smallest and largest offset
  };

  IntegerLineKernel(const FilterSet& filters, const LineScheme& scheme);

  const LiftingScheme& lifting() const { return lifting_; }
  const std::vector<FixedStep>& steps() const { return steps_; }
  int phase() const { return lifting_.phase; }
  // Channel index that index j of a channel of n samples reads.
  int mirror(int channel, int j, int n) const {
    return (j >= 0 && j < n) ? j : mirror_index(j, n, lifting_.ends[channel][0], lifting_.ends[channel][1]);
  }

  // Forward, a line of 2n samples into c[0..n), d[0..n). Throws
  // WaveletError when a value leaves int32 (only possible for high-gain
  // sets at depths real data never reaches).
  void analyze_line(const int32_t* f, int n, int32_t* c, int32_t* d) const;
  // Forward, heightwise: 2n rows of xcount samples into n coarse rows (c)
  // and n detail rows (d). Split the columns, not the rows, across threads.
  void analyze_rows(const int32_t* f, std::ptrdiff_t f_stride, int n, int xcount, int32_t* c,
                    std::ptrdiff_t c_stride, int32_t* d, std::ptrdiff_t d_stride) const;

  // As LineKernel: fine samples [j0, j1) from the coarse and detail windows
  // [i0, i0 + len), which must cover needed().
  void synthesize_line(const int32_t* c, const int32_t* d, int i0, int len, int n, int j0, int j1,
                       int32_t* out) const;
  void synthesize_rows(const int32_t* c, std::ptrdiff_t c_stride, const int32_t* d, std::ptrdiff_t d_stride,
                       int i0, int len, int n, int j0, int j1, int xcount, int32_t* out,
                       std::ptrdiff_t out_stride) const;
  void needed(int n, int j0, int j1, int* lo, int* hi) const;

  // One step on one row: target[x] += sign * round(sum_t w_t src[t][x]).
  // Forward callers pass `overflow` to learn whether a value left int32.
  static void lift_row(const FixedStep& step, int32_t* target, const int32_t* const* src, int xcount, int sign,
                       bool* overflow);

 private:
  struct Range {
    int lo = 0, hi = -1;  // inclusive; empty when lo > hi
    bool empty() const { return lo > hi; }
  };
  static constexpr int kMaxSteps = 12;
  using Requirements = std::array<std::array<Range, 2>, kMaxSteps + 1>;
  // Index ranges of y0, y1 needed before each step of the inverse: [0] are
  // the fine samples' own channels, [steps] what the coefficients must cover.
  void requirements(int n, int j0, int j1, Requirements* req) const;
  Range mirrored_hull(int channel, Range r, const FixedStep& st, int n) const;
  // ext[e - e0] = channel sample mirror(e) for e in [e0, e1]; v[i - base] is sample i.
  void extend(int channel, const int32_t* v, int base, int n, int e0, int e1, int32_t* ext) const;

  LiftingScheme lifting_;
  std::vector<FixedStep> steps_;
};

}  // namespace lw
