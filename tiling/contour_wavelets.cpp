#include "tiling/contour_wavelets.h"

#include <stdexcept>

#include "wavelet/dense_matrix.h"

namespace lw::tiling {
namespace {

// <phi_i, phi_j> for the hat function: 2/3, 1/6 for neighbours.
double gram(int i, int j) { return i == j ? 2.0 / 3.0 : (i - j == 1 || j - i == 1) ? 1.0 / 6.0 : 0.0; }
// <phi(2t-1), phi_i>: 1/4 for i = 0, 1 (its support [0, 1] meets theirs by halves).
double rhs(int i) { return (i == 0 || i == 1) ? 0.25 : 0.0; }

}  // namespace

ContourFilters contour_filters(int nonzero) {
  if (nonzero < 2 || nonzero % 2 != 0)
    throw std::invalid_argument("the number of non-zero alpha terms must be even and at least 2");
  // alpha_j for j in [first, first + nonzero), symmetric about 1/2.
  const int first = 1 - nonzero / 2, n = nonzero;
  // Minimise ||phi(2t-1) - sum alpha_j phi_j||^2 subject to sum_j alpha_j <phi_j, 1> = <phi(2t-1), 1>,
  // i.e. sum alpha_j = 1/2 (so that <psi, 1> = 0): the KKT system
  //   [2G 1; 1^T 0] [alpha; lambda] = [2b; 1/2].
  // (Read literally as min ||G alpha - b|| the appendix's problem gives
  // -7/100, 8/25, ... for four terms; this projection gives Table 1.)
  DenseMatrix kkt(n + 1, n + 1);
  std::vector<double> r(n + 1);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) kkt(i, j) = 2 * gram(first + i, first + j);
    kkt(i, n) = kkt(n, i) = 1.0;
    r[i] = 2 * rhs(first + i);
  }
  r[n] = 0.5;
  bool ok;
  const DenseMatrix inv = inverse(kkt, &ok);
  if (!ok) throw std::invalid_argument("singular constrained least-squares system");
  ContourFilters f;
  f.alpha.first = first;
  f.alpha.values.assign(n, 0.0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= n; ++j) f.alpha.values[i] += inv(i, j) * r[j];
  const auto alpha = [&](int j) { return f.alpha.at(j); };
  // p: the linear B-spline refinement phi(t) = 1/2 phi(2t+1) + phi(2t) + 1/2 phi(2t-1).
  f.p = {-1, {0.5, 1.0, 0.5}};
  // b: the detail is a fine odd sample minus the mean of its neighbours.
  f.b = {0, {-0.5, 1.0, -0.5}};
  // q (equation 6): psi's fine-level coefficients.
  const int q0 = 2 * first - 1, q1 = 2 * (first + n - 1) + 1;
  f.q.first = q0;
  for (int k = q0; k <= q1; ++k) {
    double v;
    if (k % 2 == 0) v = -alpha(k / 2);
    else if (k == 1) v = 1 - 0.5 * alpha(0) - 0.5 * alpha(1);
    else v = -0.5 * (alpha((k - 1) / 2) + alpha((k + 1) / 2));
    f.q.values.push_back(v);
  }
  // a (equations 7, 8): a_(-2k) and a_(1-2k) = alpha_k.
  const int a0 = 1 - 2 * (first + n - 1) - 1, a1 = -2 * (first - 1);
  f.a.first = a0;
  for (int i = a0; i <= a1; ++i) {
    double v;
    if (i % 2 == 0) {
      const int k = -i / 2;
      v = k == 0 ? 1 - 0.5 * (alpha(0) + alpha(1)) : -0.5 * (alpha(k) + alpha(k + 1));
    } else {
      v = alpha((1 - i) / 2);
    }
    f.a.values.push_back(v);
  }
  return f;
}

namespace {
int wrap(int i, int n) { return ((i % n) + n) % n; }
}  // namespace

void contour_analyze(const ContourFilters& f, const std::vector<double>& fine, std::vector<double>* coarse,
                     std::vector<double>* detail) {
  const int n = static_cast<int>(fine.size());
  if (n < 2 || n % 2 != 0) throw std::invalid_argument("a contour level needs an even number of vertices");
  coarse->assign(n / 2, 0.0);
  detail->assign(n / 2, 0.0);
  for (int j = 0; j < n / 2; ++j) {
    for (int k = f.a.first; k <= f.a.last(); ++k) (*coarse)[j] += f.a.at(k) * fine[wrap(2 * j + k, n)];
    for (int k = f.b.first; k <= f.b.last(); ++k) (*detail)[j] += f.b.at(k) * fine[wrap(2 * j + k, n)];
  }
}

void contour_synthesize(const ContourFilters& f, const std::vector<double>& coarse, const std::vector<double>& detail,
                        std::vector<double>* fine) {
  const int h = static_cast<int>(coarse.size()), n = 2 * h;
  if (h < 1 || detail.size() != coarse.size()) throw std::invalid_argument("coarse and detail sizes differ");
  fine->assign(n, 0.0);
  for (int j = 0; j < h; ++j) {
    for (int k = f.p.first; k <= f.p.last(); ++k) (*fine)[wrap(2 * j + k, n)] += f.p.at(k) * coarse[j];
    for (int k = f.q.first; k <= f.q.last(); ++k) (*fine)[wrap(2 * j + k, n)] += f.q.at(k) * detail[j];
  }
}

}  // namespace lw::tiling
