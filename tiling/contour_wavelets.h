// Contour wavelets of Meyers, "Multiresolution Tiling" (section 2.2,
// Appendix A): the linear B-spline scaling function phi and the single-knot
// wavelet psi(t) = phi(2t-1) - sum_j alpha_j phi(t-j), with alpha chosen by
// constrained least squares for a finite number of non-zero terms, and the
// periodic filter bank that applies them to closed contours (x and y
// separately). Pure compute; the first piece of the tiling module.
//
// Conventions (Table 1's indices): analysis c_j = sum_k a_k f_(2j+k),
// d_j = sum_k b_k f_(2j+k); synthesis f_i = sum_j p_(i-2j) c_j + q_(i-2j) d_j,
// all indices modulo the contour's length.
#pragma once
#include <vector>

namespace lw::tiling {

// A filter with its first index: values[0] is the coefficient of index `first`.
struct IndexedFilter {
  int first = 0;
  std::vector<double> values;
  double at(int i) const {
    const int k = i - first;
    return (k >= 0 && k < static_cast<int>(values.size())) ? values[k] : 0.0;
  }
  int last() const { return first + static_cast<int>(values.size()) - 1; }
};

struct ContourFilters {
  IndexedFilter alpha;  // alpha_j of equation 5
  IndexedFilter a, b, p, q;
};

// alpha with `nonzero` terms (an even number >= 2, centred on t = 1/2): the
// least-squares projection of phi(2t-1) into V^0 restricted to those terms,
// subject to <psi, 1> = 0 (Appendix A). The filters follow from equations
// 6-8 (a, q) and the B-spline refinement (p) and lazy detail (b).
// Throws std::invalid_argument for an odd or too small count.
ContourFilters contour_filters(int nonzero = 4);

// One level on a closed contour coordinate of even length n: n/2 coarse and
// n/2 detail values; and back.
void contour_analyze(const ContourFilters& f, const std::vector<double>& fine, std::vector<double>* coarse,
                     std::vector<double>* detail);
void contour_synthesize(const ContourFilters& f, const std::vector<double>& coarse, const std::vector<double>& detail,
                        std::vector<double>* fine);

}  // namespace lw::tiling
