// The primer's Haar transforms: its worked example, normalization, perfect
// reconstruction in 1D and both 2D orders, orthonormality (energy kept).
#include "wavelet/haar.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

namespace lw {
namespace {

TEST(Haar, PrimerExample) {
  double a[4] = {9, 7, 3, 5};
  haar_decompose(a, 4, HaarNorm::kAverages);
  EXPECT_DOUBLE_EQ(a[0], 6);
  EXPECT_DOUBLE_EQ(a[1], 2);
  EXPECT_DOUBLE_EQ(a[2], 1);
  EXPECT_DOUBLE_EQ(a[3], -1);
  double n[4] = {9, 7, 3, 5};
  haar_decompose(n, 4);  // normalized: [6 2 1/sqrt2 -1/sqrt2]
  EXPECT_NEAR(n[0], 6, 1e-12);
  EXPECT_NEAR(n[1], 2, 1e-12);
  EXPECT_NEAR(n[2], 1 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(n[3], -1 / std::sqrt(2.0), 1e-12);
  haar_reconstruct(n, 4);
  EXPECT_NEAR(n[0], 9, 1e-12);
  EXPECT_NEAR(n[3], 5, 1e-12);
}

TEST(Haar, PerfectReconstructionAndEnergy) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-100, 100);
  for (int lw2 = 0; lw2 <= 6; ++lw2)
    for (int lh2 = 0; lh2 <= 5; ++lh2) {
      const int w = 1 << lw2, h = 1 << lh2;
      std::vector<double> img(w * h);
      for (double& v : img) v = u(rng);
      double energy = 0;  // the image as a function on [0,1]^2: pixel area 1 / (w h)
      for (double v : img) energy += v * v / (w * h);
      std::vector<double> s = img;
      haar_standard_decompose(s.data(), w, h);
      double es = 0;
      for (double v : s) es += v * v;
      EXPECT_NEAR(es, energy, 1e-9 * energy);  // orthonormal basis: Parseval
      haar_standard_reconstruct(s.data(), w, h);
      for (int i = 0; i < w * h; ++i) ASSERT_NEAR(s[i], img[i], 1e-9);
      if (w == h) {
        std::vector<double> ns = img;
        haar_nonstandard_decompose(ns.data(), w);
        double en = 0;
        for (double v : ns) en += v * v;
        EXPECT_NEAR(en, energy, 1e-9 * energy);
        haar_nonstandard_reconstruct(ns.data(), w);
        for (int i = 0; i < w * h; ++i) ASSERT_NEAR(ns[i], img[i], 1e-9);
      }
      std::vector<double> a = img;
      haar_standard_decompose(a.data(), w, h, HaarNorm::kAverages);
      EXPECT_NEAR(a[0], std::accumulate(img.begin(), img.end(), 0.0) / (w * h), 1e-9);  // the mean
      haar_standard_reconstruct(a.data(), w, h, HaarNorm::kAverages);
      for (int i = 0; i < w * h; ++i) ASSERT_NEAR(a[i], img[i], 1e-9);
    }
  double bad[3] = {1, 2, 3};
  EXPECT_THROW(haar_decompose(bad, 3), std::invalid_argument);
}

// Nonstandard on a 2 x 2 image: average, then the three details.
TEST(Haar, NonstandardTwoByTwo) {
  double c[4] = {1, 3, 5, 7};
  haar_nonstandard_decompose(c, 2, HaarNorm::kAverages);
  EXPECT_DOUBLE_EQ(c[0], 4);   // mean
  EXPECT_DOUBLE_EQ(c[1], -1);  // left - right, halved
  EXPECT_DOUBLE_EQ(c[2], -2);  // top - bottom, halved
  EXPECT_DOUBLE_EQ(c[3], 0);
}

}  // namespace
}  // namespace lw
