#include "wavelet/streaming_decompose.h"

#include "wavelet/error.h"
#include "wavelet/sizing.h"

namespace lw {

// One level: heightwise on a ring of input rows, then widthwise on each
// coarse row; the coarse half feeds the next stage (or the sink at the last).
struct StreamingDecomposer::Stage {
  Stage(const BalancedScheme& s, int level, int w, int h, int first_row)
      : kern(s.filters(), s.level(level)), k(level), width(w), height(h), received(first_row),
        ring(kRing * static_cast<size_t>(w)), ring_row(kRing, -1), c(w), d(w), line(w), idx(kern.max_taps()),
        ptrs(kern.max_taps()) {
    next_out = first_output(first_row);
  }

  static constexpr int kRing = 32;  // rows kept: far more than any filter's reach

  LineKernel<float> kern;
  int k, width, height;
  int received = 0, next_out = 0;
  std::vector<float> ring;
  std::vector<int> ring_row;  // which input row each ring slot holds
  std::vector<float> c, d, line;
  std::vector<int> idx;
  std::vector<const float*> ptrs;

  // The first output whose taps (detail and coarse) all lie at or below
  // row `first`: 0 for a whole image. Taps move down with the output, so
  // every later output's do too.
  int first_output(int first) {
    if (first == 0) return 0;
    const int nh = height / 2;
    for (int i = 0; i < nh; ++i) {
      bool ok = true;
      for (bool detail : {false, true}) {
        const int taps = kern.analysis_rows(nh, i, detail, idx.data());
        for (int t = 0; t < taps; ++t) ok = ok && idx[t] >= first;
      }
      if (ok) return i;
    }
    return nh;
  }

  // Gathers the rows output i reads; false while one has not arrived yet.
  bool gather(int i, bool detail, int* taps) {
    *taps = kern.analysis_rows(height / 2, i, detail, idx.data());
    for (int t = 0; t < *taps; ++t) {
      if (idx[t] >= received) return false;
      const int slot = idx[t] % kRing;
      LW_ASSERT(ring_row[slot] == idx[t]);  // still in the ring
      ptrs[t] = ring.data() + static_cast<size_t>(slot) * width;
    }
    return true;
  }
};

StreamingDecomposer::StreamingDecomposer(const BalancedScheme& scheme, int width, int height, int levels, Sink sink,
                                         int first_level, int first_row)
    : sink_(std::move(sink)) {
  check_levels(width << (first_level - 1), height << (first_level - 1), first_level - 1 + levels, scheme,
               "streaming decompose");
  if (levels == 0) throw WaveletError("streaming decompose", "needs at least one level");
  for (int k = first_level; k < first_level + levels; ++k) {
    const int shift = k - first_level;
    stages_.push_back(std::make_unique<Stage>(scheme, k, width >> shift, height >> shift, first_row));
    first_row = stages_.back()->next_out;  // the next level's first row: this level's first coarse output
  }
}

StreamingDecomposer::~StreamingDecomposer() = default;

bool StreamingDecomposer::done() const { return stages_.back()->next_out == stages_.back()->height / 2; }

void StreamingDecomposer::push_row(const float* row) { push(0, row); }

void StreamingDecomposer::push(size_t level, const float* row) {
  Stage& s = *stages_[level];
  LW_ASSERT(s.received < s.height);
  const int slot = s.received % Stage::kRing;
  std::copy(row, row + s.width, s.ring.begin() + static_cast<std::ptrdiff_t>(slot) * s.width);
  s.ring_row[slot] = s.received++;
  const int nh = s.height / 2, nw = s.width / 2;
  const bool last = level + 1 == stages_.size();
  int taps_d, taps_c;
  // Rows at the bottom edge can complete several outputs at once.
  while (s.next_out < nh && s.gather(s.next_out, false, &taps_c) && s.gather(s.next_out, true, &taps_d)) {
    s.kern.combine_analysis(s.ptrs.data(), true, s.width, s.d.data());
    s.gather(s.next_out, false, &taps_c);
    s.kern.combine_analysis(s.ptrs.data(), false, s.width, s.c.data());
    const int i = s.next_out++;
    sink_(nh + i, 0, s.width, s.d.data());  // heightwise details k.1
    s.kern.analyze_line(s.c.data(), nw, s.line.data(), s.line.data() + nw);
    sink_(i, nw, nw, s.line.data() + nw);   // widthwise details k.2
    if (last) sink_(i, 0, nw, s.line.data());  // the coarse image of level L
    else push(level + 1, s.line.data());       // the next level's next row
  }
}

}  // namespace lw
