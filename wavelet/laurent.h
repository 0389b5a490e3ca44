// Laurent polynomials sum_t c_t w^t, as the operators of a polyphase filter
// bank: (P x)[i] = sum_t c_t x[i + t]. Composing operators multiplies the
// polynomials, which is what the Euclidean algorithm of Daubechies and
// Sweldens ("Factoring wavelet transforms into lifting steps", 1998) needs.
#pragma once
#include <vector>

namespace lw {

struct Laurent {
  int lo = 0;             // exponent of c[0]
  std::vector<double> c;  // coefficients of w^lo, w^(lo+1), ...

  bool zero() const { return c.empty(); }
  int hi() const { return lo + static_cast<int>(c.size()) - 1; }
  // hi - lo; -1 for the zero polynomial.
  int span() const { return static_cast<int>(c.size()) - 1; }
  double at(int t) const { return (t < lo || t > hi()) ? 0.0 : c[t - lo]; }
  // Drops (near-)zero end coefficients; `eps` relative to the largest.
  Laurent& trim(double eps = 1e-12);
};

Laurent operator*(const Laurent& a, const Laurent& b);
Laurent operator-(const Laurent& a, const Laurent& b);
Laurent operator+(const Laurent& a, const Laurent& b);
Laurent scaled(const Laurent& a, double s);
Laurent monomial(double coef, int exponent);

}  // namespace lw
