// Wavelet compression by discarding small coefficients (the primer, part 1
// section 3.3). Magnitudes must be comparable across levels: in an
// orthonormal basis (normalized Haar) the coefficients themselves; for other
// bases each coefficient times the L2 norm of its synthesis function (see
// pipeline/store_compress for the balanced filters).
#pragma once
#include <cstddef>
#include <vector>

#include "wavelet/band_norms.h"
#include "wavelet/plane.h"
#include "wavelet/roi.h"

namespace lw {

// The primer's Compress: binary search for the threshold tau such that
// discarding every magnitude < tau leaves a squared L2 error (the sum of
// their squares) under epsilon^2, as large as possible. Stops when the
// interval no longer changes which coefficients are discarded. Infinite
// magnitudes are never discarded.
double l2_threshold(const std::vector<double>& magnitudes, double epsilon);

// The threshold that keeps the ceil(fraction x count) largest magnitudes.
double keep_fraction_threshold(const std::vector<double>& magnitudes, double fraction);

struct L1Result {
  long long kept = 0, total = 0;
  double error = 0;  // sum over pixels of |original - compressed|
};

// The primer's greedy L1 scheme on the normalized nonstandard Haar transform
// of an n x n image (as haar_nonstandard_decompose leaves it): coefficients
// are visited from the smallest and discarded while the image's L1 error
// (sum of |pixel error|) stays under epsilon. Zeroes them in place.
L1Result greedy_l1_nonstandard_haar(double* coefficients, int n, double epsilon);

// A query window reconstructed from a fraction of its coefficients (the
// viewer's control): `base` read with every sample whose weighted magnitude
// |c| x norms.weight(x, y) is under `threshold` set to zero.
template <class T>
class ThresholdedSource : public CoefficientSource<T> {
 public:
  ThresholdedSource(const CoefficientSource<T>& base, const BandNorms& norms, double threshold)
      : base_(base), norms_(norms), threshold_(threshold) {}
  void read(const Rect& r, T* dst, std::ptrdiff_t dst_stride) const override;

 private:
  const CoefficientSource<T>& base_;
  const BandNorms& norms_;
  double threshold_;
};

// The threshold that keeps the largest `fraction` of the coefficients in
// `footprint` (the rectangles a window reads), by weighted magnitude.
template <class T>
double window_threshold(const CoefficientSource<T>& src, const std::vector<Rect>& footprint, const BandNorms& norms,
                        double fraction);

}  // namespace lw
