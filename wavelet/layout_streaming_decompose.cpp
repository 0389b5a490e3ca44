#include "wavelet/layout_streaming_decompose.h"

#include <algorithm>

#include "wavelet/error.h"
#include "wavelet/sizing.h"

namespace lw {
namespace {

// decompose() alternates the two parities' kernels by level (layouts.cpp).
const LineScheme& parity_scheme(const BalancedScheme& s, int level) { return s.level((level - 1) % 2 + 1); }

}  // namespace

// One heightwise level on `width` columns of `height` rows: a ring of its
// input rows (for nonstandard, already transformed widthwise).
struct LayoutStreamingDecomposer::Stage {
  Stage(const BalancedScheme& s, int level, int w, int h)
      : kern(s.filters(), parity_scheme(s, level)), width(w), height(h), ring_rows(2 * kern.max_taps() + 8),
        ring(ring_rows * static_cast<size_t>(w)), ring_row(ring_rows, -1), c(w), d(w), idx(kern.max_taps()),
        ptrs(kern.max_taps()) {}

  LineKernel<float> kern;
  int width, height;
  // Rows kept: an output reads max_taps() consecutive rows (folded back
  // inwards at the edges), and rows arrive one at a time; twice that and a
  // margin. (Standard's rings are full width: with 65536-wide RGB they are
  // a good part of the build's memory.)
  int ring_rows;
  int received = 0, next_out = 0;
  std::vector<float> ring;
  std::vector<int> ring_row;  // which input row each ring slot holds
  std::vector<float> c, d;
  std::vector<int> idx;
  std::vector<const float*> ptrs;

  float* slot_for_next() {
    LW_ASSERT(received < height);
    const int slot = received % ring_rows;
    ring_row[slot] = received;
    return ring.data() + static_cast<size_t>(slot) * width;
  }

  // Gathers the rows output i reads; false while one has not arrived yet.
  bool gather(int i, bool detail) {
    const int taps = kern.analysis_rows(height / 2, i, detail, idx.data());
    for (int t = 0; t < taps; ++t) {
      if (idx[t] >= received) return false;
      const int slot = idx[t] % ring_rows;
      LW_ASSERT(ring_row[slot] == idx[t]);  // still in the ring
      ptrs[t] = ring.data() + static_cast<size_t>(slot) * width;
    }
    return true;
  }
};

LayoutStreamingDecomposer::LayoutStreamingDecomposer(const BalancedScheme& scheme, Layout layout, int width,
                                                     int height, int levels, Sink sink)
    : layout_(layout), width_(width), line_(width), tmp_(width), sink_(std::move(sink)) {
  if (layout == Layout::kBalanced)
    throw WaveletError("streaming decompose", "the balanced layout streams through StreamingDecomposer");
  check_levels(width, height, levels, scheme, "streaming decompose");
  if (levels == 0) throw WaveletError("streaming decompose", "needs at least one level");
  for (int k = 1; k <= levels; ++k) {
    const int w = layout == Layout::kStandard ? width : width >> (k - 1);
    stages_.push_back(std::make_unique<Stage>(scheme, k, w, height >> (k - 1)));
    if (layout == Layout::kStandard) row_kernels_.emplace_back(scheme.filters(), parity_scheme(scheme, k));
  }
}

LayoutStreamingDecomposer::~LayoutStreamingDecomposer() = default;

bool LayoutStreamingDecomposer::done() const { return stages_.back()->next_out == stages_.back()->height / 2; }

void LayoutStreamingDecomposer::push_row(const float* row) {
  if (layout_ == Layout::kNonstandard) return push(0, row);
  // Standard: the row's whole 1D transform first, level by level on its
  // coarse part, as decompose()'s row steps do it.
  std::copy(row, row + width_, line_.begin());
  for (size_t k = 0; k < row_kernels_.size(); ++k) {
    const int w = width_ >> k;
    row_kernels_[k].analyze_line(line_.data(), w / 2, tmp_.data(), tmp_.data() + w / 2);
    std::copy(tmp_.begin(), tmp_.begin() + w, line_.begin());
  }
  push(0, line_.data());
}

void LayoutStreamingDecomposer::push(size_t level, const float* row) {
  Stage& s = *stages_[level];
  const int nh = s.height / 2, nw = s.width / 2;
  float* slot = s.slot_for_next();
  if (layout_ == Layout::kNonstandard) s.kern.analyze_line(row, nw, slot, slot + nw);  // the level's row step
  else std::copy(row, row + s.width, slot);
  ++s.received;
  const bool last = level + 1 == stages_.size();
  // Rows at the bottom edge can complete several outputs at once.
  while (s.next_out < nh && s.gather(s.next_out, false) && s.gather(s.next_out, true)) {
    s.kern.combine_analysis(s.ptrs.data(), true, s.width, s.d.data());
    s.gather(s.next_out, false);
    s.kern.combine_analysis(s.ptrs.data(), false, s.width, s.c.data());
    const int i = s.next_out++;
    sink_(nh + i, 0, s.width, s.d.data());  // heightwise details of this level
    // Standard: the coarse row goes on whole. Nonstandard: its widthwise
    // detail half is final, its coarse half is the next level's row.
    const int on = layout_ == Layout::kStandard ? s.width : nw;
    if (on < s.width) sink_(i, nw, nw, s.c.data() + nw);
    if (last) sink_(i, 0, on, s.c.data());
    else push(level + 1, s.c.data());
  }
}

}  // namespace lw
