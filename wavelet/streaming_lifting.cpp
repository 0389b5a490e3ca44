#include "wavelet/streaming_lifting.h"

#include <algorithm>
#include <cstring>

#include "wavelet/error.h"
#include "wavelet/sizing.h"

namespace lw {
namespace {

// The rows of one channel version, produced in order, the last few kept.
struct RowStream {
  int width = 0, ring = 0;
  int first = 0;     // the first row this stream holds (0 but in a band of a distributed build)
  int produced = 0;  // rows first .. produced - 1 exist
  std::vector<int32_t> rows;
  std::vector<int> tag;  // which row each slot holds

  void init(int w, int r, int first_row) {
    width = w;
    ring = r;
    first = produced = first_row;
    rows.assign(static_cast<size_t>(w) * r, 0);
    tag.assign(r, -1);
  }
  int32_t* slot(int i) { return rows.data() + static_cast<size_t>(i % ring) * width; }
  const int32_t* get(int i) const {
    LW_ASSERT(i >= first && i < produced && tag[i % ring] == i);  // still in the ring
    return rows.data() + static_cast<size_t>(i % ring) * width;
  }
  int32_t* next() {
    int32_t* s = slot(produced);
    tag[produced % ring] = produced;
    return s;
  }
};

}  // namespace

struct IntegerStreamingDecomposer::Stage {
  Stage(const BalancedScheme& s, int level, int w, int h, int first_row)
      : kern(s.filters(), s.level(level)), width(w), height(h), received(first_row) {
    int reach = 4;
    for (const auto& st : kern.steps()) reach += st.reach_hi - st.reach_lo + 2;
    const int ring = 2 * reach + 8;
    const size_t count = 2 + kern.steps().size();
    streams.resize(count);
    // Stream 0/1: the input channels (row r is row r >> 1 of channel
    // (r - phase) & 1); stream 2 + k: step k's output.
    const int first_channel = (first_row - kern.phase()) & 1;
    streams[first_channel].init(w, ring, first_row >> 1);
    streams[1 - first_channel].init(w, ring, (first_row + 1) >> 1);
    int latest[2] = {0, 1};
    for (size_t k = 0; k < kern.steps().size(); ++k) {
      const int x = kern.steps()[k].target;
      inputs.push_back({latest[x], latest[1 - x]});
      streams[2 + k].init(w, ring, first_computable(k, streams[latest[x]].first, streams[latest[1 - x]].first));
      latest[x] = static_cast<int>(2 + k);
    }
    final_stream[0] = latest[0];
    final_stream[1] = latest[1];
    emitted[0] = streams[latest[0]].first;
    emitted[1] = streams[latest[1]].first;
    c.resize(w / 2);
    d.resize(w / 2);
  }

  IntegerLineKernel kern;
  int width, height;
  int received = 0;
  std::vector<RowStream> streams;
  std::vector<std::pair<int, int>> inputs;  // per step: (previous version of the target, the other channel)
  int final_stream[2];
  int emitted[2] = {0, 0};
  std::vector<int32_t> c, d;

  // The first row of step k's output whose inputs exist: the previous
  // version's row from prev_first on, the other channel's from
  // other_first on. 0 for a whole image; taps move down with the row.
  int first_computable(size_t k, int prev_first, int other_first) const {
    if (prev_first == 0 && other_first == 0) return 0;
    const auto& st = kern.steps()[k];
    const int n = height / 2, oc = 1 - st.target;
    for (int i = prev_first; i < n; ++i) {
      bool ok = true;
      for (const auto& tap : st.taps) ok = ok && kern.mirror(oc, i + tap.offset, n) >= other_first;
      if (ok) return i;
    }
    return n;
  }

  // Computes every row that can be computed now. True when any was.
  bool advance() {
    const int n = height / 2;
    bool any = false;
    const int32_t* src[16];
    for (size_t k = 0; k < kern.steps().size(); ++k) {
      const auto& st = kern.steps()[k];
      RowStream& out = streams[2 + k];
      const RowStream& prev = streams[inputs[k].first];
      const RowStream& other = streams[inputs[k].second];
      const int oc = 1 - st.target;
      while (out.produced < n && prev.produced > out.produced) {
        const int i = out.produced;
        bool ready = true;
        for (size_t t = 0; t < st.taps.size() && ready; ++t) {
          const int j = kern.mirror(oc, i + st.taps[t].offset, n);
          ready = j >= other.first && j < other.produced;
        }
        if (!ready) break;
        for (size_t t = 0; t < st.taps.size(); ++t) src[t] = other.get(kern.mirror(oc, i + st.taps[t].offset, n));
        int32_t* row = out.next();
        std::memcpy(row, prev.get(i), sizeof(int32_t) * width);
        bool overflow = false;
        IntegerLineKernel::lift_row(st, row, src, width, +1, &overflow);
        if (overflow)
          throw WaveletError("integer transform", "a coefficient leaves the 32-bit range; use fewer levels or --transform float");
        ++out.produced;
        any = true;
      }
    }
    return any;
  }
};

IntegerStreamingDecomposer::IntegerStreamingDecomposer(const BalancedScheme& scheme, int width, int height, int levels,
                                                       Sink sink, int first_level, int first_row)
    : sink_(std::move(sink)) {
  check_levels(width << (first_level - 1), height << (first_level - 1), first_level - 1 + levels, scheme,
               "streaming decompose");
  if (levels == 0) throw WaveletError("streaming decompose", "needs at least one level");
  for (int k = first_level; k < first_level + levels; ++k) {
    const int shift = k - first_level;
    stages_.push_back(std::make_unique<Stage>(scheme, k, width >> shift, height >> shift, first_row));
    first_row = stages_.back()->emitted[0];  // the next level's first row: this level's first coarse output
  }
}

IntegerStreamingDecomposer::~IntegerStreamingDecomposer() = default;

bool IntegerStreamingDecomposer::done() const {
  const Stage& s = *stages_.back();
  return s.emitted[0] == s.height / 2 && s.emitted[1] == s.height / 2;
}

void IntegerStreamingDecomposer::push_row(const int32_t* row) { push(0, row); }

void IntegerStreamingDecomposer::push(size_t level, const int32_t* row) {
  Stage& s = *stages_[level];
  LW_ASSERT(s.received < s.height);
  const int r = s.received++;
  const int ph = s.kern.phase();
  const int ch = ((r - ph) & 1) ? 1 : 0;
  RowStream& in = s.streams[ch];
  std::memcpy(in.next(), row, sizeof(int32_t) * s.width);
  ++in.produced;
  const int nh = s.height / 2, nw = s.width / 2;
  const bool last = level + 1 == stages_.size();
  while (s.advance()) {
  }
  // Detail rows (k.1) go straight out; coarse rows split widthwise.
  RowStream& dst = s.streams[s.final_stream[1]];
  for (; s.emitted[1] < dst.produced; ++s.emitted[1]) sink_(nh + s.emitted[1], 0, s.width, dst.get(s.emitted[1]));
  RowStream& cst = s.streams[s.final_stream[0]];
  for (; s.emitted[0] < cst.produced; ++s.emitted[0]) {
    const int i = s.emitted[0];
    s.kern.analyze_line(cst.get(i), nw, s.c.data(), s.d.data());
    sink_(i, nw, nw, s.d.data());  // widthwise details k.2
    if (last) sink_(i, 0, nw, s.c.data());
    else push(level + 1, s.c.data());
  }
}

}  // namespace lw
