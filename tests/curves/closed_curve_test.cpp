// Closed curves on the contour wavelets: exact round trip, sweep edits
// broad at level 0 (half the outline) and local at the finest, continuous smoothing, fitting
// within a tolerance.
#include "curves/closed_curve.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace lw::curves {
namespace {

std::vector<Point> star(int n) {
  std::vector<Point> p;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n, r = 50 * (1 + 0.2 * std::sin(5 * t) + 0.03 * std::sin(23 * t));
    p.push_back({r * std::cos(t), 0.7 * r * std::sin(t)});
  }
  return p;
}

TEST(ClosedCurve, RoundTripIsTheArcLengthSamples) {
  const std::vector<Point> outline = star(500);
  for (int j : {0, 3, 7}) {
    const ClosedMultiresCurve c(outline, j);
    const std::vector<Point> v = c.vertices(), s = closed_arc_length_samples(outline, 4 << j);
    ASSERT_EQ(v.size(), s.size());
    for (size_t i = 0; i < v.size(); ++i) ASSERT_NEAR(std::hypot(v[i].x - s[i].x, v[i].y - s[i].y), 0, 1e-9);
    EXPECT_EQ(c.at_level(0).size(), 4u);
  }
  EXPECT_THROW(ClosedMultiresCurve({{0, 0}, {1, 1}}, 3), std::invalid_argument);
}

TEST(ClosedCurve, SweepEditsAreGlobalAtLevelZeroAndLocalAtTheFinest) {
  const std::vector<Point> outline = star(400);
  const std::vector<Point> before = ClosedMultiresCurve(outline, 6).vertices();
  for (int level : {0, 6}) {
    ClosedMultiresCurve c(outline, 6);
    c.move_vertex(level, 1, {0, 10});
    const std::vector<Point> after = c.vertices();
    int moved = 0;
    for (size_t i = 0; i < after.size(); ++i) moved += std::hypot(after[i].x - before[i].x, after[i].y - before[i].y) > 1e-6;
    if (level == 0) {  // a level-0 hat spans two of the four base edges: half the outline
      EXPECT_GT(moved, static_cast<int>(after.size()) * 2 / 5);
    } else {
      EXPECT_EQ(moved, 1);
    }
  }
}

TEST(ClosedCurve, SmoothingIsContinuousInTheLevel) {
  const ClosedMultiresCurve c(star(300), 5);
  const auto a = c.smoothed(2), b = c.smoothed(2.5), d = c.smoothed(3), full = c.smoothed(5);
  const auto v = c.vertices();
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(b[i].x, (a[i].x + d[i].x) / 2, 1e-9);
    EXPECT_NEAR(full[i].y, v[i].y, 1e-9);
  }
}

// Distance from q to the closed polygon through `p`, measured here rather
// than trusted from the fit's own report.
double distance_to_polygon(const Point& q, const std::vector<Point>& p) {
  double best = 1e300;
  for (size_t i = 0; i < p.size(); ++i) {
    const Point &a = p[i], &b = p[(i + 1) % p.size()];
    const double ex = b.x - a.x, ey = b.y - a.y, len2 = ex * ex + ey * ey;
    const double t = len2 > 0 ? std::clamp(((q.x - a.x) * ex + (q.y - a.y) * ey) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, std::hypot(a.x + t * ex - q.x, a.y + t * ey - q.y));
  }
  return best;
}

TEST(ClosedCurve, FitMeetsItsTolerance) {
  const std::vector<Point> outline = star(2000);
  for (double tol : {2.0, 0.5, 0.1}) {
    const ClosedCurveFit f = fit_closed_curve(outline, tol);
    EXPECT_LE(f.max_error, tol) << tol;
    EXPECT_LT(f.kept, f.total) << tol;
    const std::vector<Point> v = f.curve.vertices();
    double worst = 0;
    for (const Point& q : outline) worst = std::max(worst, distance_to_polygon(q, v));
    EXPECT_LE(worst, tol) << tol;
    EXPECT_NEAR(worst, f.max_error, 1e-9) << tol;  // the report is the measured error
  }
}

}  // namespace
}  // namespace lw::curves
