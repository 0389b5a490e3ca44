// Closed multiresolution curves: the periodic filter bank of the tiling
// module's contour wavelets (Meyers: linear B-spline scaling function,
// single-knot wavelet, Table 1) on a closed polygon resampled by arc length
// to 2^J vertices, so a closed outline can be smoothed, edited and fitted
// like an open curve.
#pragma once
#include <vector>

#include "curves/multires_curve.h"
#include "tiling/contour_wavelets.h"

namespace lw::curves {

class ClosedMultiresCurve {
 public:
  // `outline` (closed: the last point joins the first) sampled at 2^finest
  // points evenly along its length, then analysed down to 4 vertices.
  // Throws std::invalid_argument with fewer than 3 distinct points.
  ClosedMultiresCurve(const std::vector<Point>& outline, int finest);

  int finest() const { return finest_; }
  // Vertices at level j (4 x 2^j of them): details below j included.
  std::vector<Point> at_level(int j) const;
  std::vector<Point> vertices() const { return at_level(finest_); }
  // Continuous level f: the fraction f - floor(f) of level floor(f)'s details.
  std::vector<Point> smoothed(double level) const;
  // Sweep edit: move vertex k of level j, keeping the finer details.
  void move_vertex(int level, int k, Point delta);

  std::vector<Point>& details(int j) { return details_[j]; }
  const std::vector<Point>& details(int j) const { return details_[j]; }

 private:
  void analyse(int level, std::vector<Point> c);

  int finest_;
  tiling::ContourFilters filters_;
  std::vector<Point> coarse_;                // 4 vertices
  std::vector<std::vector<Point>> details_;  // details_[j]: from level j to j+1
};

// The closed outline sampled at n points evenly spaced along its length.
std::vector<Point> closed_arc_length_samples(const std::vector<Point>& outline, int n);

struct ClosedCurveFit {
  ClosedMultiresCurve curve;  // with the discarded details zeroed
  long long kept = 0, total = 0;
  double max_error = 0;  // largest distance from an arc-length sample to its vertex
};

// Fewest wavelet coefficients (largest |(dx, dy)| first, binary search)
// whose closed curve stays within `tolerance` of the outline's 2^finest
// arc-length samples, with finest the first level whose samples are within
// tolerance of the outline itself (at most 14).
ClosedCurveFit fit_closed_curve(const std::vector<Point>& outline, double tolerance);

}  // namespace lw::curves
