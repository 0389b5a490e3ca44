// Tilings between two contours: the optimizing algorithm against brute
// force, band validity for every method, resampling.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <algorithm>

#include "tiling/greedy_tiling.h"
#include "tiling/multires_tiling.h"
#include "tiling/optimal_tiling.h"
#include "tiling/resample.h"

namespace lw::tiling {
namespace {

// A wobbly closed curve ("real-shaped": a star-ish blob with noise).
Contour blob(int n, double z, std::mt19937& rng, double r0 = 10) {
  std::uniform_real_distribution<double> u(-1, 1);
  const double a1 = u(rng), a2 = u(rng), ph = u(rng) * 3;
  Contour c;
  c.z = z;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    const double r = r0 * (1 + 0.25 * a1 * std::sin(3 * t + ph) + 0.15 * a2 * std::cos(5 * t)) + 0.3 * u(rng);
    c.points.push_back({r * std::cos(t) + 0.5 * u(rng), r * std::sin(t)});
  }
  return c;
}

TEST(OptimalTiling, EqualsBruteForceOnRandomPairs) {
  std::mt19937 rng(3);
  for (int t = 0; t < 40; ++t) {
    const int m = 3 + static_cast<int>(rng() % 30), n = 3 + static_cast<int>(rng() % 30);
    const Contour p = blob(m, 0, rng), q = blob(n, 2.5, rng, 8 + (rng() % 5));
    for (TileCost cost : {TileCost::kArea, TileCost::kSpanLength}) {
      const Band fast = optimal_tiling(p, q, cost), slow = optimal_tiling_brute_force(p, q, cost);
      ASSERT_TRUE(is_valid_band(fast, m, n)) << m << "x" << n;
      EXPECT_NEAR(fast.cost, slow.cost, 1e-9 * slow.cost) << m << "x" << n;
      double sum = 0;
      for (const BandTriangle& tri : fast.triangles) sum += triangle_cost(p, q, tri, cost);
      EXPECT_NEAR(sum, fast.cost, 1e-9 * fast.cost);
    }
  }
}

TEST(OptimalTiling, VeryDifferentSizes) {
  std::mt19937 rng(8);
  const Contour p = blob(80, 0, rng), q = blob(10, 1, rng);
  const Band b = optimal_tiling(p, q);
  EXPECT_TRUE(is_valid_band(b, 80, 10));
  EXPECT_NEAR(b.cost, optimal_tiling_brute_force(p, q).cost, 1e-9 * b.cost);
}

TEST(GreedyTiling, ValidBandsNoCheaperThanOptimal) {
  std::mt19937 rng(11);
  for (int t = 0; t < 20; ++t) {
    const int m = 3 + static_cast<int>(rng() % 40), n = 3 + static_cast<int>(rng() % 40);
    const Contour p = blob(m, 0, rng), q = blob(n, 2, rng);
    const double best = optimal_tiling(p, q).cost;
    for (GreedyRule rule : {GreedyRule::kShorterDiagonal, GreedyRule::kNormalizedArcLength}) {
      const Band g = greedy_tiling(p, q, rule);
      ASSERT_TRUE(is_valid_band(g, m, n));
      EXPECT_GE(g.cost, best - 1e-9 * best);
    }
  }
}

TEST(Contour, OrientationAndValidity) {
  std::mt19937 rng(2);
  Contour c = blob(12, 0, rng);
  std::reverse(c.points.begin(), c.points.end());
  EXPECT_LT(signed_area(c.points), 0);
  make_counter_clockwise(&c);
  EXPECT_GT(signed_area(c.points), 0);
  Band broken;
  broken.triangles = {{0, 0, true}, {1, 0, true}};
  EXPECT_FALSE(is_valid_band(broken, 3, 3));
}

TEST(Resample, BisectsLongestEdgesKeepingOriginals) {
  Contour c;
  c.points = {{0, 0}, {10, 0}, {10, 1}, {0, 1}, {0, 0.5}};  // two long edges, three short
  const Contour r = resample_to(c);
  ASSERT_EQ(r.points.size(), 8u);
  // Originals in order; the three new vertices bisect the long edges.
  EXPECT_DOUBLE_EQ(r.points[0].x, 0);
  EXPECT_DOUBLE_EQ(r.points[1].x, 5);   // (0,0)-(10,0) halved
  EXPECT_DOUBLE_EQ(r.points[2].x, 10);
  int new_on_top = 0;
  for (const Point2& pt : r.points) new_on_top += (pt.y == 1 && pt.x > 0 && pt.x < 10);
  EXPECT_EQ(new_on_top, 2);  // both long edges halved, then one half again (ties go to the later edge)
  EXPECT_EQ(next_power_of_two(64), 64);
  EXPECT_EQ(next_power_of_two(65), 128);
  EXPECT_THROW(resample_to(c, 4), std::invalid_argument);
}

}  // namespace
}  // namespace lw::tiling

namespace lw::tiling {
namespace {

// Filter-bank multiresolution tiling: a valid band between the resampled
// contours, never cheaper than the optimum, and close to it (Meyers reports
// cost ratios near 1 at base 64; we require a median >= 0.95 at base 16).
TEST(MultiresTiling, ValidAndNearOptimal) {
  std::mt19937 rng(21);
  std::vector<double> ratios;
  for (int t = 0; t < 12; ++t) {
    const Contour p = blob(100 + static_cast<int>(rng() % 100), 0, rng), q = blob(90 + static_cast<int>(rng() % 120), 2, rng);
    MultiresOptions o;
    o.base = 16;
    const MultiresResult r = filter_bank_tiling(p, q, o);
    const int m = static_cast<int>(r.p.points.size()), n = static_cast<int>(r.q.points.size());
    EXPECT_EQ(m & (m - 1), 0);  // powers of two
    ASSERT_TRUE(is_valid_band(r.band, m, n));
    EXPECT_LE(r.base_p, 16);
    EXPECT_GT(r.edges_examined, 0);
    const double best = optimal_tiling(r.p, r.q).cost;
    EXPECT_GE(r.band.cost, best - 1e-9 * best);
    ratios.push_back(best / r.band.cost);
  }
  std::sort(ratios.begin(), ratios.end());
  EXPECT_GE(ratios[ratios.size() / 2], 0.95);
}

// A base case as large as the contours is the optimizing algorithm itself.
TEST(MultiresTiling, LargeBaseIsOptimal) {
  std::mt19937 rng(4);
  const Contour p = blob(64, 0, rng), q = blob(32, 1.5, rng);
  MultiresOptions o;
  o.base = 64;
  const MultiresResult r = filter_bank_tiling(p, q, o);
  EXPECT_NEAR(r.band.cost, optimal_tiling(r.p, r.q).cost, 1e-9 * r.band.cost);
  o.base = 2;
  EXPECT_THROW(filter_bank_tiling(p, q, o), std::invalid_argument);
}

}  // namespace
}  // namespace lw::tiling
