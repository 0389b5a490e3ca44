// Multiresolution curves: round trips, Figure 4's sweep edits (level 0
// moves everything, the finest level a local part), smoothing, character
// replacement, fitting within a tolerance.
#include "curves/multires_curve.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace lw::curves {
namespace {

std::vector<Point> wiggle(int n) {
  std::vector<Point> p;
  for (int i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / (n - 1);
    p.push_back({100 * t, 20 * std::sin(6 * t) + 3 * std::sin(40 * t)});
  }
  return p;
}

TEST(MultiresCurve, RoundTripAndLevels) {
  for (int d = 0; d <= 3; ++d) {
    const int J = 6;
    const std::vector<Point> c = wiggle(function_count(d, J));
    const MultiresCurve m(d, J, c);
    const std::vector<Point> back = m.control();
    ASSERT_EQ(back.size(), c.size());
    for (size_t i = 0; i < c.size(); ++i) {
      ASSERT_NEAR(back[i].x, c[i].x, 1e-9) << i;
      ASSERT_NEAR(back[i].y, c[i].y, 1e-9) << i;
    }
    EXPECT_EQ(static_cast<int>(m.at_level(2).size()), function_count(d, 2));
  }
}

TEST(MultiresCurve, SweepEditsAreGlobalAtLevelZeroAndLocalAtTheFinest) {
  const int d = 3, J = 7;
  const std::vector<Point> c = wiggle(function_count(d, J));
  for (int level : {0, J}) {
    MultiresCurve m(d, J, c);
    m.move_control_point(level, level == 0 ? 1 : 60, {0, 10});
    const std::vector<Point> after = m.control();
    int moved = 0;
    for (size_t i = 0; i < c.size(); ++i) moved += std::fabs(after[i].y - c[i].y) > 1e-6;
    if (level == 0) EXPECT_GT(moved, static_cast<int>(c.size()) * 3 / 4);  // the whole curve
    else EXPECT_EQ(moved, 1);                                          // one control point
  }
}

TEST(MultiresCurve, SmoothingIsContinuousInTheLevel) {
  const int d = 3, J = 6;
  const MultiresCurve m(d, J, wiggle(function_count(d, J)));
  const auto a = m.smoothed(3.0), b = m.smoothed(3.5), c = m.smoothed(4.0), full = m.smoothed(J);
  const auto l3 = m.at_level(3);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(b[i].y, (a[i].y + c[i].y) / 2, 1e-9);  // linear in the fraction
    EXPECT_NEAR(full[i].y, m.control()[i].y, 1e-9);
  }
  // Level 3 smoothing is the level-3 curve: same points on the curve.
  for (double u : {0.1, 0.37, 0.8}) EXPECT_NEAR(curve_point(d, J, a, u).y, curve_point(d, 3, l3, u).y, 1e-9);
}

TEST(MultiresCurve, CharacterComesFromTheOtherCurve) {
  const int d = 3, J = 6, m = function_count(d, J);
  std::vector<Point> straight, wavy;
  for (int i = 0; i < m; ++i) {
    const double t = static_cast<double>(i) / (m - 1);
    straight.push_back({100 * t, 0});
    wavy.push_back({100 * t, 2 * std::sin(60 * t)});
  }
  MultiresCurve a(d, J, straight);
  const MultiresCurve b(d, J, wavy);
  a.replace_character(b, 3);
  double amp = 0;
  for (const Point& p : a.control()) amp = std::max(amp, std::fabs(p.y));
  EXPECT_GT(amp, 1.0);  // the straight line took the waves
}

TEST(MultiresCurve, FitMeetsItsToleranceWithFewCoefficients) {
  std::vector<Point> dense;
  for (int i = 0; i < 2000; ++i) {
    const double t = i / 1999.0;
    dense.push_back({200 * t, 30 * std::sin(5 * t) + (t > 0.5 ? 10 * std::exp(-400 * (t - 0.6) * (t - 0.6)) : 0)});
  }
  for (double tol : {1.0, 0.3, 0.1}) {
    const CurveFit f = fit_curve(3, dense, tol);
    EXPECT_LE(f.max_error, tol);
    EXPECT_LT(f.kept, f.total);
    const std::vector<Point> c = f.curve.control();
    const std::vector<double> u = chord_parameters(dense);
    for (size_t i = 0; i < dense.size(); i += 7) {
      const Point p = curve_point(3, f.curve.finest(), c, u[i]);
      ASSERT_LE(std::hypot(p.x - dense[i].x, p.y - dense[i].y), tol + 1e-9);
    }
  }
  EXPECT_THROW(fit_curve(3, {{0, 0}}, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace lw::curves
