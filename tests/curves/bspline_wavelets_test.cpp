// Endpoint-interpolating B-spline wavelets, degrees 0-3: the refinement
// relation, <Phi^(j-1)|Psi^(j-1)> = 0, an invertible [P|Q] (perfect
// reconstruction through the banded solve), partition of unity.
#include "curves/bspline_wavelets.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace lw::curves {
namespace {

TEST(BsplineWavelets, RefinementRelation) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u01(0, 1);
  for (int d = 0; d <= 3; ++d)
    for (int j = 1; j <= 6; ++j) {
      const BandedColumns p = refinement_matrix(d, j);
      ASSERT_EQ(p.rows, function_count(d, j));
      ASSERT_EQ(p.cols(), function_count(d, j - 1));
      for (int t = 0; t < 20; ++t) {
        const double u = u01(rng);
        const std::vector<double> coarse = basis_values(d, j - 1, u), fine = basis_values(d, j, u);
        double unity = 0;
        for (double v : fine) unity += v;
        EXPECT_NEAR(unity, 1, 1e-12);
        for (int c = 0; c < p.cols(); ++c) {
          double s = 0;
          for (int r = 0; r < p.rows; ++r) s += fine[r] * p.at(r, c);
          ASSERT_NEAR(s, coarse[c], 1e-12) << "d " << d << " j " << j << " u " << u;
        }
      }
    }
}

TEST(BsplineWavelets, WaveletsAreOrthogonalToCoarseFunctions) {
  for (int d = 0; d <= 3; ++d)
    for (int j = 1; j <= 6; ++j) {
      const BandedColumns p = refinement_matrix(d, j), q = wavelet_matrix(d, j);
      ASSERT_EQ(q.cols(), 1 << (j - 1));
      const auto g = gram_matrix(d, j);
      for (int c = 0; c < p.cols(); ++c)
        for (int w = 0; w < q.cols(); ++w) {
          double s = 0;
          for (int a = 0; a < p.rows; ++a)
            for (int b = 0; b < p.rows; ++b) s += p.at(a, c) * g[a][b] * q.at(b, w);
          ASSERT_NEAR(s, 0, 1e-10) << "d " << d << " j " << j;
        }
      // Minimal support: interior wavelets of degree d span 3d + 2 fine coefficients (Chui's semi-orthogonal splines).
      if (j >= 5) {
        EXPECT_EQ(static_cast<int>(q.values[q.cols() / 2].size()), 3 * d + 2) << d;
      }
    }
}

TEST(BsplineWavelets, BandedSolvePerfectReconstruction) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-10, 10);
  for (int d = 0; d <= 3; ++d)
    for (int j = 1; j <= 9; ++j) {
      const LevelFilterBank bank(d, j);
      std::vector<double> fine(bank.fine_count()), c, w, back;
      for (double& v : fine) v = u(rng);
      bank.decompose(fine, &c, &w);
      bank.reconstruct(c, w, &back);
      for (size_t i = 0; i < fine.size(); ++i) ASSERT_NEAR(back[i], fine[i], 1e-9) << "d " << d << " j " << j;
      // A coarse curve has no details.
      std::vector<double> coarse(bank.coarse_count()), zero(bank.fine_count() - bank.coarse_count(), 0.0), f2, c2, w2;
      for (double& v : coarse) v = u(rng);
      bank.reconstruct(coarse, zero, &f2);
      bank.decompose(f2, &c2, &w2);
      for (double v : w2) ASSERT_NEAR(v, 0, 1e-9);
    }
  EXPECT_THROW(refinement_matrix(4, 2), std::invalid_argument);
}

}  // namespace
}  // namespace lw::curves
