#include "wavelet/dense_matrix.h"

#include <cmath>
#include <utility>

#include "wavelet/error.h"

namespace lw {

DenseMatrix multiply(const DenseMatrix& x, const DenseMatrix& y) {
  LW_ASSERT(x.cols == y.rows);
  DenseMatrix r(x.rows, y.cols);
  for (int i = 0; i < x.rows; ++i)
    for (int k = 0; k < x.cols; ++k) {
      const double xv = x(i, k);
      if (xv == 0.0) continue;
      for (int j = 0; j < y.cols; ++j) r(i, j) += xv * y(k, j);
    }
  return r;
}

DenseMatrix inverse(const DenseMatrix& m, bool* ok) {
  LW_ASSERT(m.rows == m.cols);
  const int n = m.rows;
  DenseMatrix a = m, inv(n, n);
  for (int i = 0; i < n; ++i) inv(i, i) = 1.0;
  *ok = true;
  for (int col = 0; col < n; ++col) {
    int piv = col;
    for (int r = col + 1; r < n; ++r)
      if (std::fabs(a(r, col)) > std::fabs(a(piv, col))) piv = r;
    if (std::fabs(a(piv, col)) < 1e-12) {
      *ok = false;
      return inv;
    }
    if (piv != col)
      for (int c = 0; c < n; ++c) {
        std::swap(a(piv, c), a(col, c));
        std::swap(inv(piv, c), inv(col, c));
      }
    const double d = a(col, col);
    for (int c = 0; c < n; ++c) {
      a(col, c) /= d;
      inv(col, c) /= d;
    }
    for (int r = 0; r < n; ++r) {
      if (r == col) continue;
      const double f = a(r, col);
      if (f == 0.0) continue;
      for (int c = 0; c < n; ++c) {
        a(r, c) -= f * a(col, c);
        inv(r, c) -= f * inv(col, c);
      }
    }
  }
  return inv;
}

double distance_to_identity(const DenseMatrix& x) {
  double worst = 0.0;
  for (int i = 0; i < x.rows; ++i)
    for (int j = 0; j < x.cols; ++j)
      worst = std::fmax(worst, std::fabs(x(i, j) - (i == j ? 1.0 : 0.0)));
  return worst;
}

}  // namespace lw
