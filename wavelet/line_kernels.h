// The one engine: applies any balanced scheme (balanced_scheme.h) to lines
// (widthwise) and to whole rows at a time (heightwise). The full transform and
// ROI reconstruction both call these, with the whole line or just a window,
// so a window's samples come out bit-identical to the full result.
#pragma once
#include <algorithm>
#include <cstddef>
#include <vector>

#include "wavelet/balanced_scheme.h"

namespace lw {

template <class T>
class LineKernel {
 public:
  LineKernel(const FilterSet& filters, const LineScheme& scheme);

  const LineScheme& scheme() const { return s_; }

  // Decomposition of a line of 2n samples f[0..2n) into c[0..n), d[0..n).
  void analyze_line(const T* f, int n, T* c, T* d) const;

  // Heightwise decomposition, one output row at a time (for streaming):
  // the fine rows (already folded by the extension) that coarse (or detail)
  // row i of a 2n-row image reads, and their weighted sum. Returns the count.
  int analysis_rows(int n, int i, bool detail, int* fine_rows) const;
  void combine_analysis(const T* const* rows, bool detail, int xcount, T* out) const;
  int max_taps() const { return static_cast<int>(std::max(a_.size(), b_.size())); }

  // Heightwise decomposition of 2n rows of `xcount` samples each: output
  // rows [i0, i1) (default all) of C and D; c and d point at row 0.
  void analyze_rows(const T* f, std::ptrdiff_t f_stride, int n, int xcount, T* c,
                    std::ptrdiff_t c_stride, T* d, std::ptrdiff_t d_stride, int i0 = 0, int i1 = -1) const;

  // Fine samples [j0, j1) of a line whose coarse length is n, written to
  // out[0 .. j1-j0). `c` and `d` hold the window [i0, i0+len) of the coarse
  // and detail samples (c[0] is c_{i0}); the window must cover needed().
  void synthesize_line(const T* c, const T* d, int i0, int len, int n, int j0, int j1, T* out) const;

  // Heightwise: fine rows [j0, j1) of `xcount` samples from windows of rows
  // [i0, i0+len) of C (c points at row i0) and of D; out points at row j0.
  void synthesize_rows(const T* c, std::ptrdiff_t c_stride, const T* d, std::ptrdiff_t d_stride,
                       int i0, int len, int n, int j0, int j1, int xcount, T* out,
                       std::ptrdiff_t out_stride) const;

  // The coarse/detail indices [*lo, *hi) that fine samples [j0, j1) read.
  void needed(int n, int j0, int j1, int* lo, int* hi) const;

 private:
  struct Tap {
    T w;
    int shift;
  };
  struct RowTap {
    T w;
    bool detail;
    int index;
  };
  void row_taps(int n, int j, std::vector<RowTap>* taps) const;
  const BoundaryRow* boundary_row(int n, int j, bool* left) const;

  LineScheme s_;
  std::vector<T> a_, b_;
  std::vector<Tap> p_taps_[2], q_taps_[2];  // by output parity
};

extern template class LineKernel<float>;
extern template class LineKernel<double>;

}  // namespace lw
