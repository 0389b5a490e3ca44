// Ear clipping: n - 2 counter-clockwise triangles whose areas sum to the
// polygon's, on random star-shaped (non-convex) polygons and collinear runs.
#include "tiling/polygon_cap.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace lw::tiling {
namespace {

double area(const std::vector<Point2>& p, const std::array<int, 3>& t) {
  const Point2 &a = p[t[0]], &b = p[t[1]], &c = p[t[2]];
  return 0.5 * ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
}

void expect_covers(const std::vector<Point2>& pts) {
  const auto tris = triangulate_polygon(pts);
  ASSERT_EQ(tris.size(), pts.size() - 2);
  double sum = 0;
  for (const auto& t : tris) {
    EXPECT_GE(area(pts, t), -1e-12);
    sum += area(pts, t);
  }
  EXPECT_NEAR(sum, signed_area(pts), 1e-9 * signed_area(pts));
}

TEST(PolygonCap, RandomStarPolygons) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> u(0.3, 1.0);
  for (int t = 0; t < 50; ++t) {
    const int n = 3 + static_cast<int>(rng() % 200);
    std::vector<Point2> pts;
    for (int i = 0; i < n; ++i) {
      const double a = 2 * M_PI * i / n, r = u(rng);
      pts.push_back({r * std::cos(a), r * std::sin(a)});
    }
    expect_covers(pts);
  }
}

TEST(PolygonCap, CollinearRuns) {
  std::vector<Point2> pts;
  for (int i = 0; i < 10; ++i) pts.push_back({static_cast<double>(i), 0});
  for (int i = 0; i < 10; ++i) pts.push_back({10, static_cast<double>(i)});
  for (int i = 0; i < 10; ++i) pts.push_back({10.0 - i, 10});
  for (int i = 0; i < 10; ++i) pts.push_back({0, 10.0 - i});
  expect_covers(pts);
}

}  // namespace
}  // namespace lw::tiling
