// The balanced multiresolution scheme of one filter set (Hasan et al. section 5),
// derived numerically instead of written out per filter:
//   1. alignment: where a and b start so that both fit n times into F'
//      (eq. 5-6) and a regular p, q inverts them (found by search);
//   2. the extension of F for decomposition: half-sample symmetric for even
//      widths, whole-sample for odd, x = max(w_a, w_b) - 2 extra samples, the
//      odd one at the "odd end" (section 5.1 step 2b);
//   3. the extensions of C and D for reconstruction (section 5.2): the exact
//      inverse of the boundary systems is computed, and the one extension type
//      per end (HS, WS, HA, WA) that reproduces it with the regular p, q is
//      found. A set for which none does (Daubechies D4, Appendix B) keeps the
//      exact inverse's boundary rows as extraordinary filters instead.
//
// Coordinates: 0-based. A line of N = 2n fine samples f_0..f_{N-1} gives
// c_0..c_{n-1} and d_0..d_{n-1};
//   c_i = sum_k a[k] f~[2i + a_origin + k],   d_i = sum_k b[k] f~[2i + b_origin + k],
//   f_j = sum_i p[j - 2i - p_origin] c~_i + sum_i q[j - 2i - q_origin] d~_i,
// where ~ marks the extended sequences.
#pragma once
#include <string>
#include <vector>

#include "wavelet/dense_matrix.h"
#include "wavelet/extension.h"
#include "wavelet/filter_set.h"

namespace lw {

enum class OddEnd { kRight, kLeft };

struct EndExtension {
  Extension type = Extension::kHalfSymmetric;
  int count = 0;  // extra samples the regular filters reach; 0: none needed
};

// One extraordinary reconstruction row near an end (asymmetric sets only).
// Left end: f_offset = sum_u c[u] c_u + d[u] d_u.
// Right end: f_{N-1-offset} = sum_u c[u] c_{n-1-u} + d[u] d_{n-1-u}.
struct BoundaryRow {
  int offset = 0;
  std::vector<double> c, d;
};

struct LineScheme {
  OddEnd odd_end = OddEnd::kRight;
  Extension fine_ext = Extension::kHalfSymmetric;
  int fine_left = 0, fine_right = 0;  // extra samples of F' at each end
  int a_origin = 0, b_origin = 0;
  int p_origin = 0, q_origin = 0;
  EndExtension c_left, c_right, d_left, d_right;
  std::vector<BoundaryRow> left_rows, right_rows;
  int min_coarse = 1;  // smallest n that this scheme reconstructs perfectly
  bool regular() const { return left_rows.empty() && right_rows.empty(); }
};

class BalancedScheme {
 public:
  // Derived once per filter set and cached; thread-safe.
  static const BalancedScheme& of(const FilterSet& filters);
  static const BalancedScheme& of(const std::string& filter_name);

  const FilterSet& filters() const { return *filters_; }
  // x of eq. (6): extra fine samples per decomposition.
  int extra_samples() const { return extra_; }
  // The scheme for decomposition level k >= 1 (level 1 splits the full
  // resolution). The odd end starts on the right and alternates.
  const LineScheme& level(int k) const {
    return (k % 2 == 1) ? odd_right_ : odd_left_;
  }
  const LineScheme& scheme(OddEnd e) const { return e == OddEnd::kRight ? odd_right_ : odd_left_; }

  explicit BalancedScheme(const FilterSet& filters);  // derives; throws WaveletError

 private:
  const FilterSet* filters_;
  int extra_ = 0;
  LineScheme odd_right_, odd_left_;
};

// Dense matrix forms for a line of 2n samples, for tests and the derivation.
// analysis: rows 0..n-1 give C, rows n..2n-1 give D; synthesis: F = S [C; D].
// `ok` is false where n is too short for the extensions.
DenseMatrix analysis_matrix(const FilterSet& f, const LineScheme& s, int n, bool* ok);
DenseMatrix synthesis_matrix(const FilterSet& f, const LineScheme& s, int n, bool* ok);

// One line of text describing a scheme, e.g.
// "F: HS 1|1  C': HS 1|HS 1  D': HA 1|HA 1".
std::string describe(const LineScheme& s);

}  // namespace lw
