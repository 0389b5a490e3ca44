#include "wavelet/line_kernels.h"

#include <algorithm>
#include <cstring>

#include "wavelet/error.h"
#include "wavelet/scratch.h"

namespace lw {
namespace {

int floor_div2(int x) { return (x >= 0) ? x / 2 : -((-x + 1) / 2); }

template <class T>
T* scratch(int slot, size_t count) {
  return thread_scratch<T>(slot, count);
}

}  // namespace

template <class T>
LineKernel<T>::LineKernel(const FilterSet& f, const LineScheme& s) : s_(s) {
  a_.assign(f.a.begin(), f.a.end());
  b_.assign(f.b.begin(), f.b.end());
  for (int rho = 0; rho < 2; ++rho) {
    for (size_t k = 0; k < f.p.size(); ++k) {
      const int t = rho - s.p_origin - static_cast<int>(k);
      if (t % 2 == 0) p_taps_[rho].push_back({static_cast<T>(f.p[k]), t / 2});
    }
    for (size_t k = 0; k < f.q.size(); ++k) {
      const int t = rho - s.q_origin - static_cast<int>(k);
      if (t % 2 == 0) q_taps_[rho].push_back({static_cast<T>(f.q[k]), t / 2});
    }
  }
}

// --- decomposition ---

template <class T>
void LineKernel<T>::analyze_line(const T* f, int n, T* c, T* d) const {
  const int N = 2 * n, L = s_.fine_left, R = s_.fine_right;
  const int E = N + L + R;
  T* ext = scratch<T>(0, E);
  std::memcpy(ext + L, f, sizeof(T) * N);
  for (int u = 0; u < L; ++u) ext[u] = f[extend_index(u - L, N, s_.fine_ext, s_.fine_ext).index];
  for (int u = L + N; u < E; ++u) ext[u] = f[extend_index(u - L, N, s_.fine_ext, s_.fine_ext).index];
  // Polyphase split: the stride-2 filters become contiguous ones.
  const int half = (E + 1) / 2;
  T* even = scratch<T>(1, 2 * half);
  T* odd = even + half;
  for (int t = 0; t < E / 2; ++t) {
    even[t] = ext[2 * t];
    odd[t] = ext[2 * t + 1];
  }
  if (E % 2) even[E / 2] = ext[E - 1];
  const auto apply = [&](const std::vector<T>& h, int origin, T* out) {
    for (size_t k = 0; k < h.size(); ++k) {
      const int u = origin + L + static_cast<int>(k);
      const T* src = ((u & 1) ? odd : even) + (u >> 1);
      const T w = h[k];
      if (k == 0)
        for (int i = 0; i < n; ++i) out[i] = w * src[i];
      else
        for (int i = 0; i < n; ++i) out[i] += w * src[i];
    }
  };
  apply(a_, s_.a_origin, c);
  apply(b_, s_.b_origin, d);
}

namespace {
constexpr int kStrip = 1024;  // columns per pass over rows: keeps them in L1/L2

template <class T>
void combine_rows(const T* const* rows, const T* w, int taps, int xcount, T* out) {
  for (int x0 = 0; x0 < xcount; x0 += kStrip) {
    const int x1 = std::min(xcount, x0 + kStrip);
    if (taps == 0) {
      for (int x = x0; x < x1; ++x) out[x] = T(0);
      continue;
    }
    {
      const T* r = rows[0];
      const T wt = w[0];
      for (int x = x0; x < x1; ++x) out[x] = wt * r[x];
    }
    for (int t = 1; t < taps; ++t) {
      const T* r = rows[t];
      const T wt = w[t];
      for (int x = x0; x < x1; ++x) out[x] += wt * r[x];
    }
  }
}
}  // namespace

template <class T>
int LineKernel<T>::analysis_rows(int n, int i, bool detail, int* fine_rows) const {
  const std::vector<T>& h = detail ? b_ : a_;
  const int origin = detail ? s_.b_origin : s_.a_origin;
  for (size_t k = 0; k < h.size(); ++k)
    fine_rows[k] = extend_index(2 * i + origin + static_cast<int>(k), 2 * n, s_.fine_ext, s_.fine_ext).index;
  return static_cast<int>(h.size());
}

template <class T>
void LineKernel<T>::combine_analysis(const T* const* rows, bool detail, int xcount, T* out) const {
  const std::vector<T>& h = detail ? b_ : a_;
  combine_rows(rows, h.data(), static_cast<int>(h.size()), xcount, out);
}

template <class T>
void LineKernel<T>::analyze_rows(const T* f, std::ptrdiff_t f_stride, int n, int xcount, T* c,
                                 std::ptrdiff_t c_stride, T* d, std::ptrdiff_t d_stride, int i0, int i1) const {
  std::vector<int> idx(max_taps());
  std::vector<const T*> rows(max_taps());
  if (i1 < 0) i1 = n;
  for (int i = i0; i < i1; ++i)
    for (bool detail : {false, true}) {
      const int taps = analysis_rows(n, i, detail, idx.data());
      for (int t = 0; t < taps; ++t) rows[t] = f + idx[t] * f_stride;
      combine_analysis(rows.data(), detail, xcount, (detail ? d + i * d_stride : c + i * c_stride));
    }
}

// --- reconstruction ---

template <class T>
const BoundaryRow* LineKernel<T>::boundary_row(int n, int j, bool* left) const {
  for (const BoundaryRow& r : s_.left_rows)
    if (r.offset == j) {
      *left = true;
      return &r;
    }
  for (const BoundaryRow& r : s_.right_rows)
    if (2 * n - 1 - r.offset == j) {
      *left = false;
      return &r;
    }
  return nullptr;
}

template <class T>
void LineKernel<T>::row_taps(int n, int j, std::vector<RowTap>* taps) const {
  taps->clear();
  bool left;
  if (const BoundaryRow* br = boundary_row(n, j, &left)) {
    for (size_t u = 0; u < br->c.size(); ++u)
      if (br->c[u] != 0.0) taps->push_back({static_cast<T>(br->c[u]), false, left ? int(u) : n - 1 - int(u)});
    for (size_t u = 0; u < br->d.size(); ++u)
      if (br->d[u] != 0.0) taps->push_back({static_cast<T>(br->d[u]), true, left ? int(u) : n - 1 - int(u)});
    return;
  }
  const int rho = j & 1, m = (j - rho) / 2;
  for (const Tap& t : p_taps_[rho]) {
    const ExtendedIndex e = extend_index(m + t.shift, n, s_.c_left.type, s_.c_right.type);
    LW_ASSERT(e.ok);
    if (e.sign != 0) taps->push_back({e.sign * t.w, false, e.index});
  }
  for (const Tap& t : q_taps_[rho]) {
    const ExtendedIndex e = extend_index(m + t.shift, n, s_.d_left.type, s_.d_right.type);
    LW_ASSERT(e.ok);
    if (e.sign != 0) taps->push_back({e.sign * t.w, true, e.index});
  }
}

template <class T>
void LineKernel<T>::needed(int n, int j0, int j1, int* lo, int* hi) const {
  int l = n, h = 0;
  std::vector<RowTap> taps;
  // Only the first and last few outputs can reach further than their
  // neighbours (extensions fold back inwards); scan a margin at each end.
  const int margin = 8 + static_cast<int>(a_.size() + b_.size());
  const auto scan = [&](int j) {
    row_taps(n, j, &taps);
    for (const RowTap& t : taps) {
      l = std::min(l, t.index);
      h = std::max(h, t.index + 1);
    }
  };
  for (int j = j0; j < std::min(j1, j0 + margin); ++j) scan(j);
  for (int j = std::max(j0 + margin, j1 - margin); j < j1; ++j) scan(j);
  for (const BoundaryRow& r : s_.left_rows)
    if (r.offset >= j0 && r.offset < j1) scan(r.offset);
  for (const BoundaryRow& r : s_.right_rows)
    if (2 * n - 1 - r.offset >= j0 && 2 * n - 1 - r.offset < j1) scan(2 * n - 1 - r.offset);
  *lo = std::min(l, h);
  *hi = h;
}

template <class T>
void LineKernel<T>::synthesize_line(const T* c, const T* d, int i0, int len, int n, int j0, int j1,
                                    T* out) const {
  if (j1 <= j0) return;
  // Extended index range each channel's taps reach.
  int m_lo[2], m_hi[2];
  for (int rho = 0; rho < 2; ++rho) {
    m_lo[rho] = floor_div2(j0 - rho + 1);
    m_hi[rho] = floor_div2(j1 - 1 - rho);
  }
  const auto reach = [&](const std::vector<Tap>* taps, int* e0, int* e1) {
    *e0 = 1 << 30;
    *e1 = -(1 << 30);
    for (int rho = 0; rho < 2; ++rho) {
      if (m_lo[rho] > m_hi[rho]) continue;
      for (const Tap& t : taps[rho]) {
        *e0 = std::min(*e0, m_lo[rho] + t.shift);
        *e1 = std::max(*e1, m_hi[rho] + t.shift);
      }
    }
  };
  int ce0, ce1, de0, de1;
  reach(p_taps_, &ce0, &ce1);
  reach(q_taps_, &de0, &de1);
  // Extended copies: the symmetric/antisymmetric extensions of C' and D'.
  const auto extend = [&](const T* src, int e0, int e1, Extension left, Extension right, T* dst) {
    for (int e = e0; e <= e1; ++e) {
      if (e >= 0 && e < n) {
        const int run = std::min(e1, n - 1) - e + 1;
        LW_ASSERT(e >= i0 && e + run <= i0 + len);
        std::memcpy(dst + (e - e0), src + (e - i0), sizeof(T) * run);
        e += run - 1;
        continue;
      }
      const ExtendedIndex x = extend_index(e, n, left, right);
      LW_ASSERT(x.ok);
      if (x.sign == 0) {
        dst[e - e0] = T(0);
      } else {
        LW_ASSERT(x.index >= i0 && x.index < i0 + len);
        dst[e - e0] = x.sign > 0 ? src[x.index - i0] : -src[x.index - i0];
      }
    }
  };
  T* cx = scratch<T>(0, static_cast<size_t>(ce1 - ce0 + 1) + (de1 - de0 + 1));
  T* dx = cx + (ce1 - ce0 + 1);
  extend(c, ce0, ce1, s_.c_left.type, s_.c_right.type, cx);
  extend(d, de0, de1, s_.d_left.type, s_.d_right.type, dx);

  T* acc = scratch<T>(1, static_cast<size_t>(j1 - j0) / 2 + 2);
  for (int rho = 0; rho < 2; ++rho) {
    const int count = m_hi[rho] - m_lo[rho] + 1;
    if (count <= 0) continue;
    for (int t = 0; t < count; ++t) acc[t] = T(0);
    for (const Tap& tp : p_taps_[rho]) {
      const T* src = cx + (m_lo[rho] + tp.shift - ce0);
      const T w = tp.w;
      for (int t = 0; t < count; ++t) acc[t] += w * src[t];
    }
    for (const Tap& tq : q_taps_[rho]) {
      const T* src = dx + (m_lo[rho] + tq.shift - de0);
      const T w = tq.w;
      for (int t = 0; t < count; ++t) acc[t] += w * src[t];
    }
    T* o = out + (2 * m_lo[rho] + rho - j0);
    for (int t = 0; t < count; ++t) o[2 * t] = acc[t];
  }
  // Extraordinary rows of asymmetric sets (e.g. D4) replace the regular result.
  if (!s_.regular()) {
    std::vector<RowTap> taps;
    const auto fix = [&](int j) {
      if (j < j0 || j >= j1) return;
      row_taps(n, j, &taps);
      T v = T(0);
      for (const RowTap& t : taps) {
        LW_ASSERT(t.index >= i0 && t.index < i0 + len);
        v += t.w * (t.detail ? d : c)[t.index - i0];
      }
      out[j - j0] = v;
    };
    for (const BoundaryRow& r : s_.left_rows) fix(r.offset);
    for (const BoundaryRow& r : s_.right_rows) fix(2 * n - 1 - r.offset);
  }
}

template <class T>
void LineKernel<T>::synthesize_rows(const T* c, std::ptrdiff_t c_stride, const T* d,
                                    std::ptrdiff_t d_stride, int i0, int len, int n, int j0, int j1,
                                    int xcount, T* out, std::ptrdiff_t out_stride) const {
  std::vector<RowTap> taps;
  std::vector<const T*> rows;
  std::vector<T> w;
  for (int j = j0; j < j1; ++j) {
    row_taps(n, j, &taps);
    rows.clear();
    w.clear();
    for (const RowTap& t : taps) {
      LW_ASSERT(t.index >= i0 && t.index < i0 + len);
      rows.push_back(t.detail ? d + (t.index - i0) * d_stride : c + (t.index - i0) * c_stride);
      w.push_back(t.w);
    }
    combine_rows(rows.data(), w.data(), static_cast<int>(rows.size()), xcount, out + (j - j0) * out_stride);
  }
}

template class LineKernel<float>;
template class LineKernel<double>;

}  // namespace lw
