#include "wavelet/lifting_kernels.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <mutex>
#include <string>
#include <tuple>

#include "wavelet/error.h"
#include "wavelet/scratch.h"

namespace lw {
namespace {

int floor_div2(int x) { return (x >= 0) ? x / 2 : -((-x + 1) / 2); }
int ceil_div2(int x) { return -floor_div2(-x); }

template <class T>
T* scratch(int slot, size_t count) {
  return thread_scratch<T>(slot, count);
}

constexpr int kStrip = 512;  // samples per accumulator pass: stays in L1

}  // namespace

namespace {
// Derivations are searches: do each once per filter set and alignment.
const LiftingScheme& cached_lifting(const FilterSet& f, const LineScheme& s) {
  static std::mutex mu;
  static std::map<std::tuple<std::string, int, int, int>, LiftingScheme> cache;
  const auto key = std::make_tuple(f.name, s.a_origin, s.b_origin, static_cast<int>(s.fine_ext));
  std::lock_guard<std::mutex> lock(mu);
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, derive_lifting(f, s)).first;
  return it->second;
}
}  // namespace

IntegerLineKernel::IntegerLineKernel(const FilterSet& filters, const LineScheme& scheme)
    : lifting_(cached_lifting(filters, scheme)) {
  LW_ASSERT(static_cast<int>(lifting_.steps.size()) <= kMaxSteps);
  for (const LiftingStep& st : lifting_.steps) {
    FixedStep fs;
    fs.target = st.target;
    double gain = 0;
    for (const LiftingTap& t : st.taps) {
      fs.taps.push_back({t.offset, static_cast<int64_t>(std::llround(std::ldexp(t.weight, kFracBits)))});
      gain += std::fabs(t.weight);
    }
    // |sum| < 2^31 * gain * 2^24 must stay inside int64.
    LW_ASSERT(gain < 64);
    fs.reach_lo = fs.taps.front().offset;
    fs.reach_hi = fs.taps.back().offset;
    for (const FixedTap& t : fs.taps) {
      fs.reach_lo = std::min(fs.reach_lo, t.offset);
      fs.reach_hi = std::max(fs.reach_hi, t.offset);
    }
    steps_.push_back(fs);
  }
}

namespace {

// One pass per strip, all taps summed in registers (int64 lanes), so the
// compiler keeps the whole step in vector registers: the taps count is a
// template parameter for the common short steps.
template <int kTaps>
void lift_strip(const IntegerLineKernel::FixedStep& st, int32_t* o, const int32_t* const* src, int x0, int len,
                int sign, bool check, bool* out_of_range) {
  constexpr int S = IntegerLineKernel::kFracBits;
  const int64_t half = int64_t(1) << (S - 1);
  int64_t w[kTaps];
  const int32_t* s[kTaps];
  for (int t = 0; t < kTaps; ++t) {
    w[t] = st.taps[t].weight;
    s[t] = src[t] + x0;
  }
  if (check) {
    bool bad = false;
    for (int x = 0; x < len; ++x) {
      int64_t a = half;
      for (int t = 0; t < kTaps; ++t) a += w[t] * s[t][x];
      const int64_t v = int64_t(o[x]) + sign * (a >> S);
      bad |= v != static_cast<int32_t>(v);
      o[x] = static_cast<int32_t>(v);
    }
    *out_of_range |= bad;
  } else {
    // Damaged input can make anything: wrap instead of overflowing.
    for (int x = 0; x < len; ++x) {
      int64_t a = half;
      for (int t = 0; t < kTaps; ++t) a += w[t] * s[t][x];
      o[x] = static_cast<int32_t>(static_cast<uint32_t>(o[x]) + static_cast<uint32_t>(sign * (a >> S)));
    }
  }
}

}  // namespace

void IntegerLineKernel::lift_row(const FixedStep& st, int32_t* target, const int32_t* const* src, int xcount,
                                 int sign, bool* overflow) {
  bool out_of_range = false;
  const int taps = static_cast<int>(st.taps.size());
  if (taps <= 4) {
    const auto run = taps == 1 ? lift_strip<1> : taps == 2 ? lift_strip<2> : taps == 3 ? lift_strip<3> : lift_strip<4>;
    run(st, target, src, 0, xcount, sign, overflow != nullptr, &out_of_range);
  } else {
    // Longer steps: accumulate tap by tap in a strip that stays in L1.
    int64_t acc[kStrip];
    const int64_t half = int64_t(1) << (kFracBits - 1);
    for (int x0 = 0; x0 < xcount; x0 += kStrip) {
      const int len = std::min(kStrip, xcount - x0);
      for (int x = 0; x < len; ++x) acc[x] = half;
      for (int t = 0; t < taps; ++t) {
        const int64_t w = st.taps[t].weight;
        const int32_t* s = src[t] + x0;
        for (int x = 0; x < len; ++x) acc[x] += w * s[x];
      }
      int32_t* o = target + x0;
      for (int x = 0; x < len; ++x) {
        const int64_t v = int64_t(o[x]) + sign * (acc[x] >> kFracBits);
        out_of_range |= v != static_cast<int32_t>(v);
        o[x] = static_cast<int32_t>(static_cast<uint32_t>(o[x]) + static_cast<uint32_t>(sign * (acc[x] >> kFracBits)));
      }
    }
  }
  if (overflow && out_of_range) *overflow = true;
}

namespace {
void throw_overflow() {
  throw WaveletError("integer transform",
                     "a coefficient leaves the 32-bit range (a high-gain filter this deep); use fewer levels "
                     "or --transform float");
}
}  // namespace

void IntegerLineKernel::analyze_line(const int32_t* f, int n, int32_t* c, int32_t* d) const {
  const int ph = phase();
  for (int i = 0; i < n; ++i) {
    c[i] = f[2 * i + ph];
    d[i] = f[2 * i + 1 - ph];
  }
  int32_t* ch[2] = {c, d};
  bool overflow = false;
  const int32_t* src[16];
  for (const FixedStep& st : steps_) {
    const int other = 1 - st.target;
    // The other channel with its mirrored ends, so the step is one stencil.
    const int e0 = st.reach_lo, e1 = n - 1 + st.reach_hi;
    int32_t* ext = scratch<int32_t>(0, static_cast<size_t>(e1 - e0 + 1));
    extend(other, ch[other], 0, n, e0, e1, ext);
    for (size_t t = 0; t < st.taps.size(); ++t) src[t] = ext + (st.taps[t].offset - e0);
    lift_row(st, ch[st.target], src, n, +1, &overflow);
  }
  if (overflow) throw_overflow();
}

void IntegerLineKernel::analyze_rows(const int32_t* f, std::ptrdiff_t f_stride, int n, int xcount, int32_t* c,
                                     std::ptrdiff_t c_stride, int32_t* d, std::ptrdiff_t d_stride) const {
  const int ph = phase();
  for (int i = 0; i < n; ++i) {
    std::memcpy(c + i * c_stride, f + (2 * i + ph) * f_stride, sizeof(int32_t) * xcount);
    std::memcpy(d + i * d_stride, f + (2 * i + 1 - ph) * f_stride, sizeof(int32_t) * xcount);
  }
  int32_t* base[2] = {c, d};
  const std::ptrdiff_t stride[2] = {c_stride, d_stride};
  bool overflow = false;
  const int32_t* src[16];
  for (const FixedStep& st : steps_) {
    const int other = 1 - st.target;
    for (int i = 0; i < n; ++i) {
      for (size_t t = 0; t < st.taps.size(); ++t)
        src[t] = base[other] + mirror(other, i + st.taps[t].offset, n) * stride[other];
      lift_row(st, base[st.target] + i * stride[st.target], src, xcount, +1, &overflow);
    }
  }
  if (overflow) throw_overflow();
}

void IntegerLineKernel::extend(int channel, const int32_t* v, int base, int n, int e0, int e1, int32_t* ext) const {
  // The samples inside [0, n) are copied as they are; only the few past the
  // ends are mirrored.
  const int in0 = std::max(e0, 0), in1 = std::min(e1, n - 1);
  if (in0 <= in1) std::memcpy(ext + (in0 - e0), v + (in0 - base), sizeof(int32_t) * (in1 - in0 + 1));
  for (int e = e0; e <= e1 && e < in0; ++e) ext[e - e0] = v[mirror(channel, e, n) - base];
  for (int e = std::max(e0, in1 + 1); e <= e1; ++e) ext[e - e0] = v[mirror(channel, e, n) - base];
}

// --- inverse on a window ---

IntegerLineKernel::Range IntegerLineKernel::mirrored_hull(int channel, Range r, const FixedStep& st, int n) const {
  Range out;
  if (r.empty()) return out;
  const int lo = r.lo + st.reach_lo, hi = r.hi + st.reach_hi;
  out.lo = std::max(lo, 0);
  out.hi = std::min(hi, n - 1);
  if (out.empty()) out = {n, -1};
  const auto take = [&](int j) {
    const int m = mirror(channel, j, n);
    out.lo = std::min(out.lo, m);
    out.hi = std::max(out.hi, m);
  };
  for (int j = lo; j <= std::min(hi, -1); ++j) take(j);
  for (int j = std::max(lo, n); j <= hi; ++j) take(j);
  return out;
}

void IntegerLineKernel::requirements(int n, int j0, int j1, Requirements* req) const {
  const int ph = phase();
  Range own[2];
  for (int ch = 0; ch < 2; ++ch) {
    const int p = ch == 0 ? ph : 1 - ph;  // channel ch holds f[2i + p]
    own[ch] = {std::max(0, ceil_div2(j0 - p)), std::min(n - 1, floor_div2(j1 - 1 - p))};
  }
  (*req)[0] = {own[0], own[1]};
  for (size_t k = 0; k < steps_.size(); ++k) {
    const FixedStep& st = steps_[k];
    const int x = st.target, y = 1 - x;
    (*req)[k + 1] = (*req)[k];
    const Range h = mirrored_hull(y, (*req)[k][x], st, n);
    if (h.empty()) continue;
    Range& ry = (*req)[k + 1][y];
    ry = ry.empty() ? h : Range{std::min(ry.lo, h.lo), std::max(ry.hi, h.hi)};
  }
}

void IntegerLineKernel::needed(int n, int j0, int j1, int* lo, int* hi) const {
  if (j1 <= j0) {
    *lo = *hi = 0;
    return;
  }
  Requirements req;
  requirements(n, j0, j1, &req);
  const auto& top = req[steps_.size()];
  int l = n, h = 0;
  for (const Range& r : top)
    if (!r.empty()) {
      l = std::min(l, r.lo);
      h = std::max(h, r.hi + 1);
    }
  *lo = std::min(l, h);
  *hi = h;
}

void IntegerLineKernel::synthesize_line(const int32_t* c, const int32_t* d, int i0, int len, int n, int j0, int j1,
                                        int32_t* out) const {
  if (j1 <= j0) return;
  Requirements req;
  requirements(n, j0, j1, &req);
  const auto& top = req[steps_.size()];
  int32_t* buf[2];
  int base[2];
  const int32_t* in[2] = {c, d};
  size_t offset = 0;
  int32_t* block = scratch<int32_t>(1, static_cast<size_t>(std::max(0, top[0].hi - top[0].lo + 1)) +
                                          std::max(0, top[1].hi - top[1].lo + 1));
  for (int ch = 0; ch < 2; ++ch) {
    base[ch] = top[ch].lo;
    buf[ch] = block + offset;
    if (top[ch].empty()) continue;
    const int count = top[ch].hi - top[ch].lo + 1;
    LW_ASSERT(top[ch].lo >= i0 && top[ch].hi < i0 + len);
    std::memcpy(buf[ch], in[ch] + (top[ch].lo - i0), sizeof(int32_t) * count);
    offset += count;
  }
  const int32_t* src[16];
  for (int k = static_cast<int>(steps_.size()) - 1; k >= 0; --k) {
    const FixedStep& st = steps_[k];
    const int x = st.target, y = 1 - x;
    const Range r = req[k][x];
    if (r.empty()) continue;
    const int e0 = r.lo + st.reach_lo, e1 = r.hi + st.reach_hi;
    int32_t* ext = scratch<int32_t>(0, static_cast<size_t>(e1 - e0 + 1));
    extend(y, buf[y], base[y], n, e0, e1, ext);
    for (size_t t = 0; t < st.taps.size(); ++t) src[t] = ext + (st.taps[t].offset - st.reach_lo);
    lift_row(st, buf[x] + (r.lo - base[x]), src, r.hi - r.lo + 1, -1, nullptr);
  }
  const int ph = phase();
  for (int j = j0; j < j1; ++j) {
    const int ch = ((j - ph) & 1) ? 1 : 0;
    const int i = floor_div2(j - (ch == 0 ? ph : 1 - ph));
    out[j - j0] = buf[ch][i - base[ch]];
  }
}

void IntegerLineKernel::synthesize_rows(const int32_t* c, std::ptrdiff_t c_stride, const int32_t* d,
                                        std::ptrdiff_t d_stride, int i0, int len, int n, int j0, int j1, int xcount,
                                        int32_t* out, std::ptrdiff_t out_stride) const {
  if (j1 <= j0) return;
  Requirements req;
  requirements(n, j0, j1, &req);
  const auto& top = req[steps_.size()];
  const int32_t* in[2] = {c, d};
  const std::ptrdiff_t in_stride[2] = {c_stride, d_stride};
  int32_t* buf[2];
  int base[2];
  size_t rows = 0;
  for (const Range& r : top) rows += r.empty() ? 0 : r.hi - r.lo + 1;
  int32_t* block = scratch<int32_t>(2, rows * xcount);
  size_t used = 0;
  for (int ch = 0; ch < 2; ++ch) {
    base[ch] = top[ch].lo;
    buf[ch] = block + used * xcount;
    if (top[ch].empty()) continue;
    LW_ASSERT(top[ch].lo >= i0 && top[ch].hi < i0 + len);
    for (int i = top[ch].lo; i <= top[ch].hi; ++i)
      std::memcpy(buf[ch] + static_cast<size_t>(i - base[ch]) * xcount, in[ch] + (i - i0) * in_stride[ch],
                  sizeof(int32_t) * xcount);
    used += top[ch].hi - top[ch].lo + 1;
  }
  const int32_t* src[16];
  for (int k = static_cast<int>(steps_.size()) - 1; k >= 0; --k) {
    const FixedStep& st = steps_[k];
    const int x = st.target, y = 1 - x;
    const Range r = req[k][x];
    for (int i = r.lo; i <= r.hi; ++i) {
      for (size_t t = 0; t < st.taps.size(); ++t)
        src[t] = buf[y] + static_cast<size_t>(mirror(y, i + st.taps[t].offset, n) - base[y]) * xcount;
      lift_row(st, buf[x] + static_cast<size_t>(i - base[x]) * xcount, src, xcount, -1, nullptr);
    }
  }
  const int ph = phase();
  for (int j = j0; j < j1; ++j) {
    const int ch = ((j - ph) & 1) ? 1 : 0;
    const int i = floor_div2(j - (ch == 0 ? ph : 1 - ph));
    std::memcpy(out + (j - j0) * out_stride, buf[ch] + static_cast<size_t>(i - base[ch]) * xcount,
                sizeof(int32_t) * xcount);
  }
}

}  // namespace lw
