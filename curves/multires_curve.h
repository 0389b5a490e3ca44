// Multiresolution curves (the primer, part 2, section 4; Finkelstein and
// Salesin): a planar endpoint-interpolating B-spline curve kept as its
// coarsest control polygon plus the wavelet details of every level, so its
// overall sweep and its character can be edited apart.
#pragma once
#include <vector>

#include "curves/bspline_wavelets.h"

namespace lw::curves {

struct Point {
  double x = 0, y = 0;
};

// A curve's coordinates apart (the filter banks work on x and y separately), and back together.
std::vector<double> xs(const std::vector<Point>& p);
std::vector<double> ys(const std::vector<Point>& p);
std::vector<Point> zip(const std::vector<double>& x, const std::vector<double>& y);

class MultiresCurve {
 public:
  // The curve of degree d whose control points at level `finest` are `control`
  // (2^finest + d of them). Throws std::invalid_argument on a count mismatch.
  MultiresCurve(int degree, int finest, const std::vector<Point>& control);

  int degree() const { return degree_; }
  int finest() const { return finest_; }

  // Control points at level j (0 .. finest): coarse c^0 rebuilt with the
  // details of levels below j (details at j and above left out).
  std::vector<Point> at_level(int j) const;
  // The whole curve at the finest level.
  std::vector<Point> control() const { return at_level(finest_); }

  // Smoothing at a continuous level f in [0, finest]: between level j =
  // floor(f) and j+1, the fraction f - j of level j's details (section 4.1).
  // Returned at the finest level.
  std::vector<Point> smoothed(double level) const;

  // Sweep editing: move control point k of level j by delta, keeping every
  // finer detail (the character). Level 0 moves the whole curve; the finest
  // level only a local part (Figure 4).
  void move_control_point(int level, int k, Point delta);

  // Character editing: the details of levels >= `from_level` replaced by
  // `other`'s (same degree and finest level), each re-expressed from the
  // other curve's local tangent/normal frame into this curve's frame.
  void replace_character(const MultiresCurve& other, int from_level);

  // Details of level j (the 2^j wavelets of V^(j+1)), in the x-y frame.
  std::vector<Point>& details(int j) { return details_[j]; }
  const std::vector<Point>& details(int j) const { return details_[j]; }
  std::vector<Point>& coarse() { return coarse_; }

 private:
  // Control points of `level` down to c^0, replacing the details below it.
  void analyse(int level, std::vector<Point> c);

  int degree_, finest_;
  std::vector<LevelFilterBank> banks_;  // banks_[j-1] between levels j-1 and j
  std::vector<Point> coarse_;           // c^0
  std::vector<std::vector<Point>> details_;
};

// The point of the curve with control points `c` (level j) at parameter u.
Point curve_point(int degree, int j, const std::vector<Point>& c, double u);

// Least-squares control points of level j for samples (chord-length
// parameters, the ends interpolated). Throws std::invalid_argument with
// fewer than 2 samples.
std::vector<Point> least_squares_fit(int degree, int j, const std::vector<Point>& samples);

// Chord-length parameters of samples in [0, 1].
std::vector<double> chord_parameters(const std::vector<Point>& samples);

struct CurveFit {
  MultiresCurve curve;   // with the discarded details zeroed
  long long kept = 0;    // non-zero coefficients (control points of level 0 count)
  long long total = 0;
  double max_error = 0;  // largest distance from a sample to the curve at its parameter
};

// Fitting within a tolerance with as few coefficients as possible: a
// least-squares fit at the finest level that meets it, then the largest
// wavelets (unit-norm, so magnitudes compare) added back in decreasing
// size, the fewest that keep every sample within `tolerance`, by binary
// search. Throws std::invalid_argument when even the finest fit misses.
CurveFit fit_curve(int degree, const std::vector<Point>& samples, double tolerance, int max_level = 12);

}  // namespace lw::curves
