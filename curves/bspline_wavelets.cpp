#include "curves/bspline_wavelets.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>


namespace lw::curves {
namespace {

void check(int degree, int j) {
  if (degree < 0 || degree > 3) throw std::invalid_argument("B-spline wavelets: degree must be 0-3, got " + std::to_string(degree));
  if (j < 0 || j > 24) throw std::invalid_argument("B-spline wavelets: level out of range");
}

// Knot i of level j: d+1 zeros, i / 2^j, d+1 ones.
double knot(int degree, int j, int i) { return std::clamp(static_cast<double>(i - degree) / (1 << j), 0.0, 1.0); }

// 4-point Gauss-Legendre on [0, 1]: exact for the degree <= 6 products of two cubics.
constexpr double kGaussX[4] = {0.0694318442029737, 0.3300094782075719, 0.6699905217924281, 0.9305681557970263};
constexpr double kGaussW[4] = {0.1739274225687269, 0.3260725774312731, 0.3260725774312731, 0.1739274225687269};

// Null vector of the rows x cols matrix a (rank < cols), by Gaussian
// elimination with full pivoting; empty when the columns are independent.
std::vector<double> null_vector(std::vector<std::vector<double>> a, int cols) {
  const int rows = static_cast<int>(a.size());
  std::vector<int> pivot_col;
  std::vector<char> is_pivot(cols, 0);
  int r = 0;
  double scale = 0;
  for (const auto& row : a)
    for (double v : row) scale = std::max(scale, std::fabs(v));
  const double tol = 1e-10 * std::max(scale, 1e-300);
  for (int c = 0; c < cols && r < rows; ++c) {
    int best = r;
    for (int i = r; i < rows; ++i)
      if (std::fabs(a[i][c]) > std::fabs(a[best][c])) best = i;
    if (std::fabs(a[best][c]) <= tol) continue;
    std::swap(a[r], a[best]);
    for (int i = 0; i < rows; ++i) {
      if (i == r) continue;
      const double f = a[i][c] / a[r][c];
      for (int k = 0; k < cols; ++k) a[i][k] -= f * a[r][k];
    }
    pivot_col.push_back(c);
    is_pivot[c] = 1;
    ++r;
  }
  int free_col = -1;
  for (int c = 0; c < cols; ++c)
    if (!is_pivot[c]) {
      free_col = c;
      break;
    }
  if (free_col < 0) return {};
  std::vector<double> x(cols, 0.0);
  x[free_col] = 1;
  for (int i = 0; i < static_cast<int>(pivot_col.size()); ++i) x[pivot_col[i]] = -a[i][free_col] / a[i][pivot_col[i]];
  return x;
}

// Least squares of a small dense system (rows x cols, full column rank) by
// its normal equations; exact data (a function of the space) solves exactly.
std::vector<double> small_least_squares(const std::vector<std::vector<double>>& a, const std::vector<double>& b) {
  const int cols = static_cast<int>(a.front().size());
  std::vector<std::vector<double>> n(cols, std::vector<double>(cols + 1, 0.0));
  for (size_t r = 0; r < a.size(); ++r)
    for (int i = 0; i < cols; ++i) {
      for (int k = 0; k < cols; ++k) n[i][k] += a[r][i] * a[r][k];
      n[i][cols] += a[r][i] * b[r];
    }
  for (int k = 0; k < cols; ++k) {
    int piv = k;
    for (int i = k + 1; i < cols; ++i)
      if (std::fabs(n[i][k]) > std::fabs(n[piv][k])) piv = i;
    std::swap(n[k], n[piv]);
    for (int i = 0; i < cols; ++i) {
      if (i == k) continue;
      const double f = n[i][k] / n[k][k];
      for (int q = k; q <= cols; ++q) n[i][q] -= f * n[k][q];
    }
  }
  std::vector<double> x(cols);
  for (int i = 0; i < cols; ++i) x[i] = n[i][cols] / n[i][i];
  return x;
}

// The Gram matrix of level j as a band: row a holds <phi_a, phi_b> for
// b = a-d .. a+d at [a (2d+1) + b - a + d].
std::vector<double> gram_band(int degree, int j) {
  const int m = function_count(degree, j), n = 1 << j, w = 2 * degree + 1;
  std::vector<double> g(static_cast<size_t>(m) * w, 0.0);
  double b[4];
  for (int k = 0; k < n; ++k)
    for (int q = 0; q < 4; ++q) {
      const int first = basis_span(degree, j, (k + kGaussX[q]) / n, b);
      for (int x = 0; x <= degree; ++x)
        for (int y = 0; y <= degree; ++y) g[static_cast<size_t>(first + x) * w + (y - x + degree)] += kGaussW[q] / n * b[x] * b[y];
    }
  return g;
}

}  // namespace

double BandedColumns::at(int r, int c) const {
  const int k = r - first[c];
  return k >= 0 && k < static_cast<int>(values[c].size()) ? values[c][k] : 0.0;
}

int function_count(int degree, int j) { return (1 << j) + degree; }

std::vector<double> level_knots(int degree, int j) {
  check(degree, j);
  std::vector<double> u;
  for (int i = 0; i < function_count(degree, j) + degree + 1; ++i) u.push_back(knot(degree, j, i));
  return u;
}

int basis_span(int degree, int j, double t, double* out) {
  // The NURBS Book, algorithm A2.2, on the interval that holds t (the last one closed at 1).
  const int n = 1 << j;
  t = std::min(1.0, std::max(0.0, t));
  const int span = std::min(static_cast<int>(t * n), n - 1) + degree;
  double left[4], right[4];
  out[0] = 1;
  for (int p = 1; p <= degree; ++p) {
    left[p] = t - knot(degree, j, span + 1 - p);
    right[p] = knot(degree, j, span + p) - t;
    double saved = 0;
    for (int r = 0; r < p; ++r) {
      const double tmp = out[r] / (right[r + 1] + left[p - r]);
      out[r] = saved + right[r + 1] * tmp;
      saved = left[p - r] * tmp;
    }
    out[p] = saved;
  }
  return span - degree;
}

std::vector<double> basis_values(int degree, int j, double t) {
  check(degree, j);
  std::vector<double> v(function_count(degree, j), 0.0);
  double b[4];
  const int first = basis_span(degree, j, t, b);
  for (int k = 0; k <= degree; ++k) v[first + k] = b[k];
  return v;
}

double evaluate(int degree, int j, const std::vector<double>& coeff, double u) {
  double b[4];
  const int first = basis_span(degree, j, u, b);
  double s = 0;
  for (int k = 0; k <= degree; ++k) s += b[k] * coeff[first + k];
  return s;
}

std::vector<std::vector<double>> gram_matrix(int degree, int j) {
  check(degree, j);
  const int m = function_count(degree, j), w = 2 * degree + 1;
  const std::vector<double> band = gram_band(degree, j);
  std::vector<std::vector<double>> g(m, std::vector<double>(m, 0.0));
  for (int a = 0; a < m; ++a)
    for (int b = std::max(0, a - degree); b <= std::min(m - 1, a + degree); ++b) g[a][b] = band[static_cast<size_t>(a) * w + (b - a + degree)];
  return g;
}

BandedColumns refinement_matrix(int degree, int j) {
  check(degree, j);
  if (j < 1) throw std::invalid_argument("P^j needs j >= 1");
  // Column r: coarse phi_r in the fine basis, from samples of its support
  // (it lies in V^j, so the small least-squares fit is exact). Local: linear in m_j.
  const int mc = function_count(degree, j - 1), mf = function_count(degree, j), n = 1 << j;
  BandedColumns p;
  p.rows = mf;
  double b[4];
  for (int r = 0; r < mc; ++r) {
    const double lo = knot(degree, j - 1, r), hi = knot(degree, j - 1, r + degree + 1);
    // Fine functions whose support overlaps (lo, hi).
    int k0 = mf, k1 = -1;
    for (int k = std::max(0, 2 * r - 2 * degree - 2); k <= std::min(mf - 1, 2 * r + 2 * degree + 2); ++k)
      if (knot(degree, j, k) < hi && knot(degree, j, k + degree + 1) > lo) k0 = std::min(k0, k), k1 = std::max(k1, k);
    std::vector<std::vector<double>> a;
    std::vector<double> rhs;
    for (int q = static_cast<int>(std::lround(lo * n)); q < static_cast<int>(std::lround(hi * n)); ++q)
      for (double gx : kGaussX) {
        const double t = (q + gx) / n;
        std::vector<double> row(k1 - k0 + 1, 0.0);
        const int ff = basis_span(degree, j, t, b);
        for (int k = 0; k <= degree; ++k)
          if (ff + k >= k0 && ff + k <= k1) row[ff + k - k0] = b[k];
        a.push_back(row);
        const int fc = basis_span(degree, j - 1, t, b);
        rhs.push_back(r >= fc && r <= fc + degree ? b[r - fc] : 0.0);
      }
    std::vector<double> v = small_least_squares(a, rhs);
    for (double& x : v)
      if (std::fabs(x) < 1e-13) x = 0;
    int lo_k = 0, hi_k = static_cast<int>(v.size()) - 1;
    while (lo_k < hi_k && v[lo_k] == 0) ++lo_k;
    while (hi_k > lo_k && v[hi_k] == 0) --hi_k;
    p.first.push_back(k0 + lo_k);
    p.values.emplace_back(v.begin() + lo_k, v.begin() + hi_k + 1);
  }
  return p;
}

BandedColumns wavelet_matrix(int degree, int j) { return wavelet_matrix(degree, j, refinement_matrix(degree, j)); }

BandedColumns wavelet_matrix(int degree, int j, const BandedColumns& p) {
  const std::vector<double> g = gram_band(degree, j);
  const int mf = p.rows, mc = p.cols(), n = mf - mc, w = 2 * degree + 1;
  const auto gram = [&](int a, int b) {
    return std::abs(a - b) > degree ? 0.0 : g[static_cast<size_t>(a) * w + (b - a + degree)];
  };
  // Rows of M = P^T I (mc x mf), each a run from m_first[r]: the wavelets are its null vectors.
  std::vector<int> m_first(mc), m_last(mc);
  std::vector<std::vector<double>> m_rows(mc);
  for (int r = 0; r < mc; ++r) {
    const int f0 = std::max(0, p.first[r] - degree);
    const int f1 = std::min(mf - 1, p.first[r] + static_cast<int>(p.values[r].size()) - 1 + degree);
    m_first[r] = f0;
    m_last[r] = f1;
    m_rows[r].assign(f1 - f0 + 1, 0.0);
    for (size_t k = 0; k < p.values[r].size(); ++k)
      for (int f = f0; f <= f1; ++f) m_rows[r][f - f0] += p.values[r][k] * gram(p.first[r] + static_cast<int>(k), f);
  }
  const auto m_at = [&](int r, int f) {
    const int k = f - m_first[r];
    return k >= 0 && k < static_cast<int>(m_rows[r].size()) ? m_rows[r][k] : 0.0;
  };
  // The shortest window of rows [s, s + len) with a null vector, starting
  // no earlier, and at most two rows later, than the previous wavelet's
  // and ending later: distinct, independent columns in order along the
  // interval (interior wavelets are translates by two fine functions).
  // Only the rows of M that reach the window take part: local work.
  const auto shortest = [&](int s_min, int s_max, int end_min, int* start) {
    for (int len = 1; len <= mf; ++len)
      for (int s = s_min; s + len <= mf && s <= s_max; ++s) {
        if (s + len - 1 <= end_min) continue;
        std::vector<std::vector<double>> sub;
        // M's rows have nondecreasing starts and ends: those that reach the window are consecutive.
        const int r0 = static_cast<int>(
            std::partition_point(m_last.begin(), m_last.end(), [&](int f1) { return f1 < s; }) - m_last.begin());
        for (int r = r0; r < mc && m_first[r] < s + len; ++r) {
          std::vector<double> row(len);
          for (int k = 0; k < len; ++k) row[k] = m_at(r, s + k);
          if (std::any_of(row.begin(), row.end(), [](double v) { return std::fabs(v) > 1e-14; })) sub.push_back(row);
        }
        std::vector<double> v = sub.empty() ? std::vector<double>(len, 1.0) : null_vector(sub, len);
        if (!v.empty() && std::fabs(v.front()) > 1e-12 && std::fabs(v.back()) > 1e-12) {
          *start = s;
          return v;
        }
      }
    throw std::logic_error("no wavelet found");
  };
  BandedColumns q;
  q.rows = mf;
  q.first.assign(n, 0);
  q.values.assign(n, {});
  const auto place = [&](int col, int s, const std::vector<double>& v, bool mirror) {
    double norm2 = 0;  // unit L2 norm: v^T I v = 1
    for (size_t a = 0; a < v.size(); ++a)
      for (size_t b = 0; b < v.size(); ++b) norm2 += v[a] * gram(s + static_cast<int>(a), s + static_cast<int>(b)) * v[b];
    const double scale = (v.front() < 0 ? -1 : 1) / std::sqrt(norm2);
    std::vector<double> out(v.size());
    for (size_t a = 0; a < v.size(); ++a) out[mirror ? v.size() - 1 - a : a] = v[a] * scale;
    q.first[col] = mirror ? mf - s - static_cast<int>(v.size()) : s;
    q.values[col] = out;
  };
  int s_prev = 0, e_prev = -1;
  for (int k = 0; k < (n + 1) / 2; ++k) {
    int s = 0;
    const bool middle = (n % 2 == 1) && k == n / 2;  // only j = 1: one wavelet, found over the whole interval
    const std::vector<double> v = middle ? shortest(0, mf, -1, &s) : shortest(s_prev, s_prev + 2, e_prev, &s);
    place(k, s, v, false);
    if (!middle) place(n - 1 - k, s, v, true);
    s_prev = s;
    e_prev = s + static_cast<int>(v.size()) - 1;
  }
  return q;
}

LevelFilterBank::LevelFilterBank(int degree, int j) : p_(refinement_matrix(degree, j)), q_(wavelet_matrix(degree, j, p_)) {
  const int n = p_.rows, mc = p_.cols();
  // Interleave the columns of [P | Q] by the centre of their rows: banded.
  std::vector<double> centre(n);
  for (int c = 0; c < n; ++c) {
    const BandedColumns& b = c < mc ? p_ : q_;
    const int cc = c < mc ? c : c - mc;
    centre[c] = b.first[cc] + (b.values[cc].size() - 1) / 2.0 + (c < mc ? 0 : 1e-3);
  }
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), 0);
  std::stable_sort(order_.begin(), order_.end(), [&](int a, int b) { return centre[a] < centre[b]; });
  for (int slot = 0; slot < n; ++slot) {
    const int c = order_[slot];
    const BandedColumns& b = c < mc ? p_ : q_;
    const int cc = c < mc ? c : c - mc;
    kl_ = std::max(kl_, b.first[cc] + static_cast<int>(b.values[cc].size()) - 1 - slot);
    ku_ = std::max(ku_, slot - b.first[cc]);
  }
  const int w = 2 * kl_ + ku_ + 1;
  lu_.assign(static_cast<size_t>(n) * w, 0.0);
  const auto a = [&](int i, int jj) -> double& { return lu_[static_cast<size_t>(i) * w + (jj - i + kl_)]; };
  for (int slot = 0; slot < n; ++slot) {
    const int c = order_[slot];
    const BandedColumns& b = c < mc ? p_ : q_;
    const int cc = c < mc ? c : c - mc;
    for (size_t k = 0; k < b.values[cc].size(); ++k) a(b.first[cc] + static_cast<int>(k), slot) = b.values[cc][k];
  }
  pivot_.resize(n);
  for (int k = 0; k < n; ++k) {
    const int last = std::min(n - 1, k + kl_);
    int p = k;
    for (int i = k + 1; i <= last; ++i)
      if (std::fabs(a(i, k)) > std::fabs(a(p, k))) p = i;
    pivot_[k] = p;
    const int right = std::min(n - 1, k + kl_ + ku_);
    if (p != k)
      for (int jj = k; jj <= right; ++jj) std::swap(a(k, jj), a(p, jj));
    if (a(k, k) == 0) throw std::logic_error("[P | Q] is singular");
    for (int i = k + 1; i <= last; ++i) {
      const double f = a(i, k) / a(k, k);
      a(i, k) = f;
      for (int jj = k + 1; jj <= right; ++jj) a(i, jj) -= f * a(k, jj);
    }
  }
}

void LevelFilterBank::decompose(const std::vector<double>& fine, std::vector<double>* coarse,
                                std::vector<double>* detail) const {
  const int n = p_.rows, mc = p_.cols(), w = 2 * kl_ + ku_ + 1;
  if (static_cast<int>(fine.size()) != n) throw std::invalid_argument("decompose: wrong number of coefficients");
  const auto a = [&](int i, int jj) { return lu_[static_cast<size_t>(i) * w + (jj - i + kl_)]; };
  std::vector<double> x = fine;
  for (int k = 0; k < n; ++k) {
    std::swap(x[k], x[pivot_[k]]);
    for (int i = k + 1; i <= std::min(n - 1, k + kl_); ++i) x[i] -= a(i, k) * x[k];
  }
  for (int k = n - 1; k >= 0; --k) {
    double s = x[k];
    for (int jj = k + 1; jj <= std::min(n - 1, k + kl_ + ku_); ++jj) s -= a(k, jj) * x[jj];
    x[k] = s / a(k, k);
  }
  coarse->assign(mc, 0.0);
  detail->assign(n - mc, 0.0);
  for (int slot = 0; slot < n; ++slot) {
    const int c = order_[slot];
    (c < mc ? (*coarse)[c] : (*detail)[c - mc]) = x[slot];
  }
}

void LevelFilterBank::reconstruct(const std::vector<double>& coarse, const std::vector<double>& detail,
                                  std::vector<double>* fine) const {
  fine->assign(p_.rows, 0.0);
  for (int c = 0; c < p_.cols(); ++c)
    for (size_t k = 0; k < p_.values[c].size(); ++k) (*fine)[p_.first[c] + k] += p_.values[c][k] * coarse[c];
  for (int c = 0; c < q_.cols(); ++c)
    for (size_t k = 0; k < q_.values[c].size(); ++k) (*fine)[q_.first[c] + k] += q_.values[c][k] * detail[c];
}

}  // namespace lw::curves
