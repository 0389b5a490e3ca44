#include "wavelet/laurent.h"

#include <algorithm>
#include <cmath>

namespace lw {

Laurent& Laurent::trim(double eps) {
  double big = 0;
  for (double v : c) big = std::max(big, std::fabs(v));
  const double tol = std::max(eps * big, 1e-14);
  size_t first = 0, last = c.size();
  while (first < last && std::fabs(c[first]) <= tol) ++first;
  while (last > first && std::fabs(c[last - 1]) <= tol) --last;
  c = std::vector<double>(c.begin() + static_cast<std::ptrdiff_t>(first), c.begin() + static_cast<std::ptrdiff_t>(last));
  lo = c.empty() ? 0 : lo + static_cast<int>(first);
  return *this;
}

Laurent operator*(const Laurent& a, const Laurent& b) {
  if (a.zero() || b.zero()) return {};
  Laurent r{a.lo + b.lo, std::vector<double>(a.c.size() + b.c.size() - 1, 0.0)};
  for (size_t i = 0; i < a.c.size(); ++i)
    for (size_t j = 0; j < b.c.size(); ++j) r.c[i + j] += a.c[i] * b.c[j];
  return r.trim();
}

Laurent operator+(const Laurent& a, const Laurent& b) {
  if (a.zero()) return b;
  if (b.zero()) return a;
  const int lo = std::min(a.lo, b.lo), hi = std::max(a.hi(), b.hi());
  Laurent r{lo, std::vector<double>(hi - lo + 1, 0.0)};
  for (int t = lo; t <= hi; ++t) r.c[t - lo] = a.at(t) + b.at(t);
  return r.trim();
}

Laurent scaled(const Laurent& a, double s) {
  Laurent r = a;
  for (double& v : r.c) v *= s;
  return r.trim();
}

Laurent operator-(const Laurent& a, const Laurent& b) { return a + scaled(b, -1.0); }

Laurent monomial(double coef, int exponent) { return Laurent{exponent, {coef}}.trim(); }

}  // namespace lw
