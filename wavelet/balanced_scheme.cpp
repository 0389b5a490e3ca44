// Derivation of balanced schemes. See balanced_scheme.h for the steps.
#include "wavelet/balanced_scheme.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>

#include "wavelet/error.h"

namespace lw {
namespace {

constexpr double kExact = 1e-9;  // derivation tolerance on exact rationals
constexpr int kBigN = 32;        // n where the two ends of a line are independent

int mod(int x, int m) { return ((x % m) + m) % m; }

// --- step 1: alignment, on a periodic line (= the bi-infinite filter bank) ---

struct Alignment {
  int sa = 0, sb = 0, op = 0, oq = 0;
};

// Periodic matrices of N = 2n samples for origins oa, ob (analysis) and op, oq.
DenseMatrix periodic_analysis(const std::vector<double>& h, int origin, int n) {
  DenseMatrix m(n, 2 * n);
  for (int i = 0; i < n; ++i)
    for (size_t k = 0; k < h.size(); ++k) m(i, mod(2 * i + origin + static_cast<int>(k), 2 * n)) += h[k];
  return m;
}
DenseMatrix periodic_synthesis(const std::vector<double>& g, int origin, int n) {
  DenseMatrix m(2 * n, n);
  for (int i = 0; i < n; ++i)
    for (size_t k = 0; k < g.size(); ++k) m(mod(2 * i + origin + static_cast<int>(k), 2 * n), i) += g[k];
  return m;
}
bool is_identity(const DenseMatrix& m) { return distance_to_identity(m) < kExact; }
bool is_zero(const DenseMatrix& m) {
  for (double x : m.v)
    if (std::fabs(x) > kExact) return false;
  return true;
}

// The synthesis origin that makes `g` invert `h` (and annihilate `other`).
bool find_synthesis_origin(const std::vector<double>& h, int oh, const std::vector<double>& other,
                           int oo, const std::vector<double>& g, int n, int* origin) {
  const int reach = static_cast<int>(h.size() + g.size() + other.size()) + 4;
  for (int o = -reach; o <= reach; ++o) {
    DenseMatrix s = periodic_synthesis(g, o, n);
    if (is_identity(multiply(periodic_analysis(h, oh, n), s)) &&
        is_zero(multiply(periodic_analysis(other, oo, n), s))) {
      *origin = o;
      return true;
    }
  }
  return false;
}

// Every alignment at which a, b, p, q form a perfect-reconstruction bank,
// most centred first, then leftmost. The longer filter starts at F'[0]; the
// shorter may start anywhere it still fits (eq. 5).
std::vector<Alignment> derive_alignments(const FilterSet& f) {
  const int wa = static_cast<int>(f.a.size()), wb = static_cast<int>(f.b.size());
  const int n = 2 * std::max(wa, wb) + 8;
  std::vector<std::pair<double, Alignment>> found;
  const int slack = std::abs(wa - wb);
  for (int s = 0; s <= slack; ++s) {
    Alignment al;
    (wa >= wb ? al.sb : al.sa) = s;
    if (!find_synthesis_origin(f.a, al.sa, f.b, al.sb, f.p, n, &al.op)) continue;
    if (!find_synthesis_origin(f.b, al.sb, f.a, al.sa, f.q, n, &al.oq)) continue;
    // Completeness: P A + Q B = I.
    DenseMatrix pa = multiply(periodic_synthesis(f.p, al.op, n), periodic_analysis(f.a, al.sa, n));
    DenseMatrix qb = multiply(periodic_synthesis(f.q, al.oq, n), periodic_analysis(f.b, al.sb, n));
    for (size_t i = 0; i < pa.v.size(); ++i) pa.v[i] += qb.v[i];
    if (!is_identity(pa)) continue;
    found.push_back({std::fabs((al.sa + (wa - 1) / 2.0) - (al.sb + (wb - 1) / 2.0)), al});
  }
  if (found.empty())
    throw WaveletError("filter " + f.name,
                       "a, b, p, q are not a perfect-reconstruction filter bank at any alignment");
  std::stable_sort(found.begin(), found.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first - 1e-12; });
  std::vector<Alignment> out;
  for (const auto& fa : found) out.push_back(fa.second);
  return out;
}

// --- matrix forms ---

template <class Fn>
bool for_each_synthesis_tap(const FilterSet& f, const LineScheme& s, int n, int j, Fn&& fn) {
  // fn(is_detail, extended_index, weight)
  const auto visit = [&](const std::vector<double>& g, int origin, bool detail) {
    for (size_t k = 0; k < g.size(); ++k) {
      const int t = j - origin - static_cast<int>(k);
      if (mod(t, 2) != 0) continue;
      fn(detail, t / 2, g[k]);
    }
  };
  visit(f.p, s.p_origin, false);
  visit(f.q, s.q_origin, true);
  (void)n;
  return true;
}

}  // namespace

DenseMatrix analysis_matrix(const FilterSet& f, const LineScheme& s, int n, bool* ok) {
  *ok = true;
  const int N = 2 * n;
  DenseMatrix m(N, N);
  const auto row = [&](const std::vector<double>& h, int origin, int r, int i) {
    for (size_t k = 0; k < h.size(); ++k) {
      const ExtendedIndex e = extend_index(2 * i + origin + static_cast<int>(k), N, s.fine_ext, s.fine_ext);
      if (!e.ok) *ok = false;
      else m(r, e.index) += e.sign * h[k];
    }
  };
  for (int i = 0; i < n; ++i) {
    row(f.a, s.a_origin, i, i);
    row(f.b, s.b_origin, n + i, i);
  }
  return m;
}

DenseMatrix synthesis_matrix(const FilterSet& f, const LineScheme& s, int n, bool* ok) {
  *ok = true;
  const int N = 2 * n;
  DenseMatrix m(N, N);
  for (int j = 0; j < N; ++j) {
    for_each_synthesis_tap(f, s, n, j, [&](bool detail, int i, double w) {
      const EndExtension& l = detail ? s.d_left : s.c_left;
      const EndExtension& r = detail ? s.d_right : s.c_right;
      const ExtendedIndex e = extend_index(i, n, l.type, r.type);
      if (!e.ok) *ok = false;
      else if (e.sign != 0) m(j, (detail ? n : 0) + e.index) += e.sign * w;
    });
  }
  const auto put = [&](const BoundaryRow& br, bool left) {
    const int j = left ? br.offset : N - 1 - br.offset;
    if (j < 0 || j >= N || br.c.size() > static_cast<size_t>(n) || br.d.size() > static_cast<size_t>(n)) {
      *ok = false;
      return;
    }
    for (int c = 0; c < N; ++c) m(j, c) = 0.0;
    for (size_t u = 0; u < br.c.size(); ++u) m(j, left ? u : n - 1 - u) += br.c[u];
    for (size_t u = 0; u < br.d.size(); ++u) m(j, n + (left ? u : n - 1 - u)) += br.d[u];
  };
  for (const BoundaryRow& br : s.left_rows) put(br, true);
  for (const BoundaryRow& br : s.right_rows) put(br, false);
  // Boundary rows of the two ends must not claim the same sample.
  for (const BoundaryRow& l : s.left_rows)
    for (const BoundaryRow& r : s.right_rows)
      if (l.offset >= N - 1 - r.offset) *ok = false;
  return m;
}

namespace {

// --- step 3: the extensions of C and D at one end ---

// Extended indices the regular synthesis reaches, over all j of a long line.
void synthesis_reach(const FilterSet& f, const LineScheme& s, int n, bool detail, int* lo, int* hi) {
  *lo = 0;
  *hi = n - 1;
  for (int j = 0; j < 2 * n; ++j)
    for_each_synthesis_tap(f, s, n, j, [&](bool d, int i, double) {
      if (d != detail) return;
      *lo = std::min(*lo, i);
      *hi = std::max(*hi, i);
    });
}

bool rows_match(const DenseMatrix& x, const DenseMatrix& y, int r0, int r1) {
  for (int r = r0; r < r1; ++r)
    for (int c = 0; c < x.cols; ++c)
      if (std::fabs(x(r, c) - y(r, c)) > kExact) return false;
  return true;
}

const Extension kTypes[] = {Extension::kHalfSymmetric, Extension::kWholeSymmetric,
                            Extension::kHalfAntisymmetric, Extension::kWholeAntisymmetric};

// Rows of the exact inverse whose regular synthesis reaches outside C or D
// at one end become extraordinary boundary rows.
void keep_boundary_rows(const FilterSet& f, LineScheme& s, const DenseMatrix& exact, int n, bool left) {
  const int N = 2 * n;
  const int half = n / 2;
  for (int j = 0; j < N; ++j) {
    bool touches = false;
    for_each_synthesis_tap(f, s, n, j, [&](bool, int i, double) {
      if (left ? i < 0 : i >= n) touches = true;
    });
    if (!touches) continue;
    BoundaryRow br;
    br.offset = left ? j : N - 1 - j;
    br.c.assign(half, 0.0);
    br.d.assign(half, 0.0);
    for (int u = 0; u < n; ++u) {
      const int col = left ? u : n - 1 - u;
      const double cv = exact(j, col), dv = exact(j, n + col);
      if (u >= half) {
        LW_ASSERT(std::fabs(cv) < kExact && std::fabs(dv) < kExact);  // rows are local
        continue;
      }
      br.c[u] = std::fabs(cv) < 1e-13 ? 0.0 : cv;
      br.d[u] = std::fabs(dv) < 1e-13 ? 0.0 : dv;
    }
    while (!br.c.empty() && br.c.back() == 0.0) br.c.pop_back();
    while (!br.d.empty() && br.d.back() == 0.0) br.d.pop_back();
    (left ? s.left_rows : s.right_rows).push_back(br);
  }
}

void derive_end(const FilterSet& f, LineScheme& s, const DenseMatrix& exact, bool left) {
  const int n = kBigN;
  int clo, chi, dlo, dhi;
  synthesis_reach(f, s, n, false, &clo, &chi);
  synthesis_reach(f, s, n, true, &dlo, &dhi);
  EndExtension& ce = left ? s.c_left : s.c_right;
  EndExtension& de = left ? s.d_left : s.d_right;
  ce.count = left ? -clo : chi - (n - 1);
  de.count = left ? -dlo : dhi - (n - 1);
  const int r0 = left ? 0 : n, r1 = left ? n : 2 * n;
  for (Extension tc : kTypes) {
    if (ce.count == 0 && tc != kTypes[0]) continue;
    for (Extension td : kTypes) {
      if (de.count == 0 && td != kTypes[0]) continue;
      ce.type = tc;
      de.type = td;
      bool ok;
      if (rows_match(synthesis_matrix(f, s, n, &ok), exact, r0, r1) && ok) return;
    }
  }
  // No symmetric/antisymmetric extension reproduces the exact inverse.
  ce.type = de.type = Extension::kZero;
  keep_boundary_rows(f, s, exact, n, left);
}

bool reconstructs(const FilterSet& f, const LineScheme& s, int n) {
  bool ok_a, ok_s;
  DenseMatrix a = analysis_matrix(f, s, n, &ok_a);
  DenseMatrix sy = synthesis_matrix(f, s, n, &ok_s);
  return ok_a && ok_s && distance_to_identity(multiply(sy, a)) < kExact;
}

// nullopt-like: returns false when this alignment's balanced decomposition is
// singular (for odd widths, the alignment that suits one odd end centres a
// filter on the mirror sample at the other and so repeats a row).
bool derive_line(const FilterSet& f, const Alignment& al, int x, OddEnd odd, LineScheme* out) {
  LineScheme s;
  s.odd_end = odd;
  const bool even = f.a.size() % 2 == 0;
  s.fine_ext = even ? Extension::kHalfSymmetric : Extension::kWholeSymmetric;
  s.fine_left = x / 2 + ((x % 2 == 1 && odd == OddEnd::kLeft) ? 1 : 0);
  s.fine_right = x - s.fine_left;
  s.a_origin = al.sa - s.fine_left;
  s.b_origin = al.sb - s.fine_left;
  s.p_origin = al.op - s.fine_left;
  s.q_origin = al.oq - s.fine_left;

  bool ok;
  DenseMatrix m = analysis_matrix(f, s, kBigN, &ok);
  LW_ASSERT(ok);
  DenseMatrix exact = inverse(m, &ok);
  if (!ok) return false;
  derive_end(f, s, exact, true);
  derive_end(f, s, exact, false);
  if (!reconstructs(f, s, kBigN))
    throw WaveletError("filter " + f.name, "derived balanced scheme does not reconstruct");
  s.min_coarse = kBigN;
  for (int nn = kBigN - 1; nn >= 1 && reconstructs(f, s, nn); --nn) s.min_coarse = nn;
  *out = s;
  return true;
}

LineScheme derive_line(const FilterSet& f, const std::vector<Alignment>& alignments, int x, OddEnd odd) {
  LineScheme s;
  for (const Alignment& al : alignments)
    if (derive_line(f, al, x, odd, &s)) return s;
  throw WaveletError("filter " + f.name, "no alignment gives an invertible balanced decomposition");
}

}  // namespace

BalancedScheme::BalancedScheme(const FilterSet& filters) : filters_(&filters) {
  const FilterSet& f = filters;
  if (f.a.empty() || f.b.empty() || f.p.empty() || f.q.empty())
    throw WaveletError("filter " + f.name, "empty filter vector");
  if ((f.a.size() + f.b.size()) % 2 != 0)
    throw WaveletError("filter " + f.name, "w_a and w_b must be both even or both odd");
  const std::vector<Alignment> al = derive_alignments(f);
  extra_ = static_cast<int>(std::max(f.a.size(), f.b.size())) - 2;  // eq. (6)
  odd_right_ = derive_line(f, al, extra_, OddEnd::kRight);
  odd_left_ = (extra_ % 2 == 1) ? derive_line(f, al, extra_, OddEnd::kLeft) : odd_right_;
  if (extra_ % 2 == 0) odd_left_.odd_end = OddEnd::kLeft;
}

const BalancedScheme& BalancedScheme::of(const FilterSet& filters) {
  static std::mutex mu;
  static std::map<const FilterSet*, std::unique_ptr<BalancedScheme>> cache;
  std::lock_guard<std::mutex> lock(mu);
  auto& slot = cache[&filters];
  if (!slot) slot = std::make_unique<BalancedScheme>(filters);
  return *slot;
}

const BalancedScheme& BalancedScheme::of(const std::string& filter_name) {
  return of(find_filter_set(filter_name));
}

std::string describe(const LineScheme& s) {
  const auto end = [](const EndExtension& e) {
    return e.count == 0 ? std::string("-") : std::string(extension_abbrev(e.type)) + " " + std::to_string(e.count);
  };
  std::string out = std::string("F': ") + extension_abbrev(s.fine_ext) + " " + std::to_string(s.fine_left) + "|" +
                    std::to_string(s.fine_right) + "  C': " + end(s.c_left) + "|" + end(s.c_right) +
                    "  D': " + end(s.d_left) + "|" + end(s.d_right);
  if (!s.regular())
    out += "  boundary rows: " + std::to_string(s.left_rows.size()) + "|" + std::to_string(s.right_rows.size());
  return out;
}

}  // namespace lw
