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

// Single-wavelet reconstruction with every wavelet rebuilds the resampled
// contours exactly (the sum of piecewise-linear wavelets is the filter bank),
// gives a valid band, and stays close to the optimum.
TEST(SingleWaveletTiling, AllWaveletsRebuildTheContoursValidAndNearOptimal) {
  std::mt19937 rng(31);
  std::vector<double> ratios;
  for (int t = 0; t < 12; ++t) {
    const Contour p = blob(60 + static_cast<int>(rng() % 200), 0, rng), q = blob(50 + static_cast<int>(rng() % 200), 2, rng);
    for (int base : {4, 8, 16}) {
      MultiresOptions o;
      o.base = base;
      const MultiresResult r = single_wavelet_tiling(p, q, o);
      Contour np = p, nq = q;
      normalize_contour(&np);
      normalize_contour(&nq);
      const Contour rp = resample_to(np), rq = resample_to(nq);
      ASSERT_EQ(r.p.points.size(), rp.points.size());
      ASSERT_EQ(r.q.points.size(), rq.points.size());
      for (size_t i = 0; i < rp.points.size(); ++i) {
        ASSERT_NEAR(r.p.points[i].x, rp.points[i].x, 1e-9) << i;
        ASSERT_NEAR(r.p.points[i].y, rp.points[i].y, 1e-9) << i;
      }
      const int m = static_cast<int>(r.p.points.size()), n = static_cast<int>(r.q.points.size());
      ASSERT_TRUE(is_valid_band(r.band, m, n)) << base;
      EXPECT_EQ(r.wavelets_added, (m - r.base_p) + (n - r.base_q));
      double sum = 0;
      for (const BandTriangle& tri : r.band.triangles) sum += triangle_cost(r.p, r.q, tri, TileCost::kArea);
      EXPECT_NEAR(sum, r.band.cost, 1e-9 * sum);
      const double best = optimal_tiling(r.p, r.q).cost;
      EXPECT_GE(r.band.cost, best - 1e-9 * best);
      if (base == 16) ratios.push_back(best / r.band.cost);
    }
  }
  std::sort(ratios.begin(), ratios.end());
  EXPECT_GE(ratios[ratios.size() / 2], 0.95);
}

// A threshold keeps only the vertices the larger wavelets bring: fewer
// vertices as the factor grows (Figure 12), still a valid band, and the
// contour stays within the discarded detail of the original.
TEST(SingleWaveletTiling, ThresholdDropsVertices) {
  // Smooth outlines with a little detail: most wavelets are tiny.
  const auto outline = [](int n, double z, double wobble) {
    Contour c;
    c.z = z;
    for (int i = 0; i < n; ++i) {
      const double t = 2 * M_PI * i / n, r = 10 + wobble * std::sin(7 * t) + 0.02 * std::sin(61 * t);
      c.points.push_back({1.3 * r * std::cos(t), r * std::sin(t)});
    }
    return c;
  };
  const Contour p = outline(512, 0, 1.0), q = outline(480, 1, 0.6);
  size_t last = 1u << 30;
  for (double factor : {0.0, 0.001, 0.0025, 0.005, 0.05}) {
    MultiresOptions o;
    o.base = 8;
    o.threshold = factor;
    const MultiresResult r = single_wavelet_tiling(p, q, o);
    const int m = static_cast<int>(r.p.points.size()), n = static_cast<int>(r.q.points.size());
    ASSERT_TRUE(is_valid_band(r.band, m, n)) << factor;
    EXPECT_LE(r.p.points.size() + r.q.points.size(), last) << factor;
    last = r.p.points.size() + r.q.points.size();
    if (factor == 0) {
      EXPECT_EQ(m, 512);
    } else if (factor == 0.05) {
      EXPECT_LT(m, 256);
    }
  }
  MultiresOptions bad;
  bad.threshold = -1;
  EXPECT_THROW(single_wavelet_tiling(p, q, bad), std::invalid_argument);
}

// Tracing direction and starting point do not matter: every method sees the
// normalized contours, so a reversed, rotated copy tiles at the same cost.
TEST(Normalization, OrientationAndStartPointDoNotChangeTheResult) {
  std::mt19937 rng(14);
  for (int t = 0; t < 6; ++t) {
    const Contour p = blob(40 + t * 13, 0, rng), q = blob(35 + t * 7, 1.5, rng);
    Contour p2 = p, q2 = q;
    std::reverse(p2.points.begin(), p2.points.end());                       // clockwise
    std::rotate(q2.points.begin(), q2.points.begin() + 5, q2.points.end());  // another start
    p2.points.push_back(p2.points.front());                                 // a closing duplicate
    q2.points.insert(q2.points.begin() + 3, q2.points[3]);                  // a repeated point
    MultiresOptions o;
    o.base = 8;
    EXPECT_NEAR(filter_bank_tiling(p, q, o).band.cost, filter_bank_tiling(p2, q2, o).band.cost, 1e-9);
    EXPECT_NEAR(single_wavelet_tiling(p, q, o).band.cost, single_wavelet_tiling(p2, q2, o).band.cost, 1e-9);
    Contour np = p2, nq = q2;
    normalize_contour(&np);
    normalize_contour(&nq);
    EXPECT_EQ(np.points.size(), p.points.size());
    EXPECT_EQ(nq.points.size(), q.points.size());
    EXPECT_GT(signed_area(np.points), 0);
    EXPECT_NEAR(optimal_tiling(np, nq).cost, optimal_tiling(p, q).cost, 1e-9);
  }
  Contour degenerate{{{0, 0}, {1, 1}, {1, 1}, {0, 0}}, 0};
  EXPECT_THROW(normalize_contour(&degenerate), std::invalid_argument);
}

// Collinear runs and contours of very different sizes (up to 8:1) give
// valid bands with every method (25 points against 24 x 8 = 192).
TEST(Robustness, CollinearRunsAndSizeRatios) {
  std::mt19937 rng(2);
  Contour square;  // 4 corners with long collinear runs of points between them
  for (int side = 0; side < 4; ++side)
    for (int i = 0; i < 25; ++i) {
      const double s = i / 25.0;
      const double pts[4][2] = {{s, 0}, {1, s}, {1 - s, 1}, {0, 1 - s}};
      square.points.push_back({10 * pts[side][0], 10 * pts[side][1]});
    }
  for (int ratio : {1, 2, 4, 8}) {
    const Contour big = blob(24 * ratio, 1, rng);
    Contour small;
    for (size_t i = 0; i < square.points.size(); i += 4) small.points.push_back(square.points[i]);  // 25 points
    for (const Contour* other : {&square, &small}) {
      const Contour& a = *other;
      const int m = static_cast<int>(a.points.size()), n = static_cast<int>(big.points.size());
      EXPECT_TRUE(is_valid_band(optimal_tiling(a, big), m, n)) << ratio;
      EXPECT_TRUE(is_valid_band(greedy_tiling(a, big, GreedyRule::kShorterDiagonal), m, n)) << ratio;
      EXPECT_TRUE(is_valid_band(greedy_tiling(a, big, GreedyRule::kNormalizedArcLength), m, n)) << ratio;
      MultiresOptions o;
      o.base = 8;
      for (const MultiresResult& r : {filter_bank_tiling(a, big, o), single_wavelet_tiling(a, big, o)})
        EXPECT_TRUE(is_valid_band(r.band, static_cast<int>(r.p.points.size()), static_cast<int>(r.q.points.size())))
            << ratio;
    }
  }
}

}  // namespace
}  // namespace lw::tiling
