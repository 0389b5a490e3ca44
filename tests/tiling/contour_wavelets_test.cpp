#include "tiling/contour_wavelets.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

namespace lw::tiling {
namespace {

// Meyers, Table 1: the non-zero terms with four non-zero alpha.
TEST(ContourWavelets, TableOne) {
  const ContourFilters f = contour_filters(4);
  const struct {
    int i;
    double a, b, p, q;
  } rows[] = {{-4, 1.0 / 28, 0, 0, 0},         {-3, -1.0 / 14, 0, 0, 1.0 / 28},   {-2, -1.0 / 8, 0, 0, 1.0 / 14},
              {-1, 9.0 / 28, 0, 0.5, -1.0 / 8}, {0, 19.0 / 28, -0.5, 1, -9.0 / 28}, {1, 9.0 / 28, 1, 0.5, 19.0 / 28},
              {2, -1.0 / 8, -0.5, 0, -9.0 / 28}, {3, -1.0 / 14, 0, 0, -1.0 / 8},     {4, 1.0 / 28, 0, 0, 1.0 / 14},
              {5, 0, 0, 0, 1.0 / 28}};
  for (const auto& r : rows) {
    EXPECT_NEAR(f.a.at(r.i), r.a, 1e-12) << "a_" << r.i;
    EXPECT_NEAR(f.b.at(r.i), r.b, 1e-12) << "b_" << r.i;
    EXPECT_NEAR(f.p.at(r.i), r.p, 1e-12) << "p_" << r.i;
    EXPECT_NEAR(f.q.at(r.i), r.q, 1e-12) << "q_" << r.i;
  }
  EXPECT_EQ(f.a.first, -4);
  EXPECT_EQ(f.a.last(), 4);
  EXPECT_EQ(f.q.first, -3);
  EXPECT_EQ(f.q.last(), 5);
}

// <psi, 1> = 0 (sum q = 0), the coarse contour keeps the mean (sum a = 1),
// and alpha approaches the infinite-support projection as terms grow.
TEST(ContourWavelets, ConstraintsForEveryTermCount) {
  for (int n : {2, 4, 6, 8, 12}) {
    const ContourFilters f = contour_filters(n);
    EXPECT_NEAR(std::accumulate(f.q.values.begin(), f.q.values.end(), 0.0), 0.0, 1e-12) << n;
    EXPECT_NEAR(std::accumulate(f.a.values.begin(), f.a.values.end(), 0.0), 1.0, 1e-12) << n;
    EXPECT_NEAR(std::accumulate(f.alpha.values.begin(), f.alpha.values.end(), 0.0), 0.5, 1e-12) << n;
  }
  EXPECT_NEAR(contour_filters(12).alpha.at(0), contour_filters(10).alpha.at(0), 1e-3);
  EXPECT_THROW(contour_filters(3), std::invalid_argument);
}

// The periodic filter bank reconstructs closed contours exactly, level after level.
TEST(ContourWavelets, PeriodicPerfectReconstruction) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-100, 100);
  for (int terms : {2, 4, 8})
    for (int n : {8, 16, 64, 256}) {
      const ContourFilters f = contour_filters(terms);
      std::vector<double> x(n);
      for (double& v : x) v = u(rng);
      std::vector<double> c = x, back;
      std::vector<std::vector<double>> details;
      while (c.size() >= 8) {
        std::vector<double> cc, d;
        contour_analyze(f, c, &cc, &d);
        details.push_back(d);
        c = cc;
      }
      for (auto it = details.rbegin(); it != details.rend(); ++it) {
        contour_synthesize(f, c, *it, &back);
        c = back;
      }
      for (int i = 0; i < n; ++i) ASSERT_NEAR(c[i], x[i], 1e-9) << "terms " << terms << " n " << n;
    }
}

}  // namespace
}  // namespace lw::tiling
