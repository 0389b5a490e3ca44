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

// Boehm's knot insertion of t into (knots, coefficient rows): every
// coefficient row is a control point (here: one row of a matrix).
void insert_knot(std::vector<double>* knots, std::vector<std::vector<double>>* rows, int degree, double t) {
  const std::vector<double>& u = *knots;
  int k = degree;  // the interval [u_k, u_k+1) that holds t
  while (k + 1 < static_cast<int>(u.size()) && u[k + 1] <= t) ++k;
  std::vector<std::vector<double>> out;
  const int m = static_cast<int>(rows->size());
  for (int i = 0; i <= m; ++i) {
    if (i <= k - degree) out.push_back((*rows)[i]);
    else if (i > k) out.push_back((*rows)[i - 1]);
    else {
      const double a = (t - u[i]) / (u[i + degree] - u[i]);
      std::vector<double> r((*rows)[i].size());
      for (size_t c = 0; c < r.size(); ++c) r[c] = (1 - a) * (*rows)[i - 1][c] + a * (*rows)[i][c];
      out.push_back(r);
    }
  }
  knots->insert(knots->begin() + k + 1, t);
  rows->swap(out);
}

BandedColumns from_dense(const std::vector<std::vector<double>>& rows, int cols) {
  BandedColumns b;
  b.rows = static_cast<int>(rows.size());
  for (int c = 0; c < cols; ++c) {
    int lo = -1, hi = -1;
    for (int r = 0; r < b.rows; ++r)
      if (std::fabs(rows[r][c]) > 1e-14) {
        if (lo < 0) lo = r;
        hi = r;
      }
    b.first.push_back(std::max(lo, 0));
    std::vector<double> v;
    for (int r = std::max(lo, 0); r <= hi; ++r) v.push_back(rows[r][c]);
    b.values.push_back(v);
  }
  return b;
}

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

}  // namespace

double BandedColumns::at(int r, int c) const {
  const int k = r - first[c];
  return k >= 0 && k < static_cast<int>(values[c].size()) ? values[c][k] : 0.0;
}

int function_count(int degree, int j) { return (1 << j) + degree; }

std::vector<double> level_knots(int degree, int j) {
  check(degree, j);
  std::vector<double> u(degree + 1, 0.0);
  const int n = 1 << j;
  for (int i = 1; i < n; ++i) u.push_back(static_cast<double>(i) / n);
  u.insert(u.end(), degree + 1, 1.0);
  return u;
}

std::vector<double> basis_values(int degree, int j, double t) {
  const std::vector<double> u = level_knots(degree, j);
  const int m = function_count(degree, j);
  t = std::min(1.0, std::max(0.0, t));
  // Cox-de Boor from degree 0; the last interval is closed at 1.
  int span = degree;
  while (span + 1 < m && u[span + 1] <= t) ++span;
  std::vector<double> n(m + degree, 0.0);
  n[span] = 1;
  for (int p = 1; p <= degree; ++p)
    for (int i = 0; i + p < static_cast<int>(u.size()) - 1 && i < m + degree - p; ++i) {
      double v = 0;
      if (u[i + p] > u[i]) v += (t - u[i]) / (u[i + p] - u[i]) * n[i];
      if (u[i + p + 1] > u[i + 1]) v += (u[i + p + 1] - t) / (u[i + p + 1] - u[i + 1]) * n[i + 1];
      n[i] = v;
    }
  n.resize(m);
  return n;
}

double evaluate(int degree, int j, const std::vector<double>& coeff, double u) {
  const std::vector<double> b = basis_values(degree, j, u);
  double s = 0;
  for (size_t i = 0; i < b.size(); ++i) s += b[i] * coeff[i];
  return s;
}

std::vector<std::vector<double>> gram_matrix(int degree, int j) {
  check(degree, j);
  const int m = function_count(degree, j), n = 1 << j;
  // 4-point Gauss-Legendre: exact for the degree <= 6 products.
  const double x[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
  const double w[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};
  std::vector<std::vector<double>> g(m, std::vector<double>(m, 0.0));
  for (int k = 0; k < n; ++k)
    for (int q = 0; q < 4; ++q) {
      const double t = (k + 0.5 + 0.5 * x[q]) / n, wt = w[q] * 0.5 / n;
      const std::vector<double> b = basis_values(degree, j, t);
      for (int a = 0; a < m; ++a)
        if (b[a] != 0)
          for (int c = 0; c < m; ++c) g[a][c] += wt * b[a] * b[c];
    }
  return g;
}

BandedColumns refinement_matrix(int degree, int j) {
  check(degree, j);
  if (j < 1) throw std::invalid_argument("P^j needs j >= 1");
  const int mc = function_count(degree, j - 1);
  std::vector<double> knots = level_knots(degree, j - 1);
  std::vector<std::vector<double>> rows(mc, std::vector<double>(mc, 0.0));
  for (int i = 0; i < mc; ++i) rows[i][i] = 1;
  const int n = 1 << (j - 1);
  for (int i = 0; i < n; ++i) insert_knot(&knots, &rows, degree, (i + 0.5) / n);
  return from_dense(rows, mc);
}

BandedColumns wavelet_matrix(int degree, int j) { return wavelet_matrix(degree, j, refinement_matrix(degree, j)); }

BandedColumns wavelet_matrix(int degree, int j, const BandedColumns& p) {
  const std::vector<std::vector<double>> g = gram_matrix(degree, j);
  const int mf = p.rows, mc = p.cols(), n = mf - mc;
  // M = P^T I (mc x mf): the wavelets are its null vectors.
  std::vector<std::vector<double>> m(mc, std::vector<double>(mf, 0.0));
  for (int c = 0; c < mc; ++c)
    for (int k = 0; k < static_cast<int>(p.values[c].size()); ++k)
      for (int f = 0; f < mf; ++f) m[c][f] += p.values[c][k] * g[p.first[c] + k][f];
  std::vector<std::vector<double>> q(mf, std::vector<double>(n, 0.0));
  // The shortest window of rows [s, s + len) with a null vector, starting
  // no earlier, and at most two rows later, than the previous wavelet's
  // and ending later: distinct, independent columns in order along the
  // interval (interior wavelets are translates by two fine functions).
  const auto shortest = [&](int s_min, int s_max, int end_min, int* start) {
    for (int len = 1; len <= mf; ++len)
      for (int s = s_min; s + len <= mf && s <= s_max; ++s) {
        if (s + len - 1 <= end_min) continue;
        std::vector<std::vector<double>> sub;
        for (int r = 0; r < mc; ++r) {
          std::vector<double> row(m[r].begin() + s, m[r].begin() + s + len);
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
  const auto place = [&](int col, int s, std::vector<double> v, bool mirror) {
    double norm2 = 0;  // unit L2 norm: v^T I v = 1
    for (size_t a = 0; a < v.size(); ++a)
      for (size_t b = 0; b < v.size(); ++b) norm2 += v[a] * g[s + a][s + b] * v[b];
    const double scale = (v.front() < 0 ? -1 : 1) / std::sqrt(norm2);
    for (size_t a = 0; a < v.size(); ++a) {
      const int row = mirror ? mf - 1 - (s + static_cast<int>(a)) : s + static_cast<int>(a);
      q[row][col] = v[a] * scale;
    }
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
  return from_dense(q, n);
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
