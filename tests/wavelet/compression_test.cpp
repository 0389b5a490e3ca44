// Compression: the binary search meets its L2 bound with the fewest
// coefficients a threshold can keep; fractions; greedy L1 meets its bound.
#include "wavelet/compression.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "wavelet/balanced_transform.h"
#include "wavelet/haar.h"

namespace lw {
namespace {

TEST(Compression, L2ThresholdMeetsTheBoundTightly) {
  std::mt19937 rng(4);
  std::exponential_distribution<double> e(1.0);
  for (int t = 0; t < 30; ++t) {
    std::vector<double> m(50 + rng() % 2000);
    for (double& v : m) v = e(rng);
    double all = 0;
    for (double v : m) all += v * v;
    const double eps = std::sqrt(all) * (0.01 + 0.3 * (rng() % 100) / 100.0);
    const double tau = l2_threshold(m, eps);
    double dropped = 0;
    double next_smallest_kept = 1e300;
    for (double v : m) {
      if (v < tau) dropped += v * v;
      else next_smallest_kept = std::min(next_smallest_kept, v);
    }
    EXPECT_LT(dropped, eps * eps);
    // Dropping the smallest kept one too would break the bound: tau is as large as it can be.
    EXPECT_GE(dropped + next_smallest_kept * next_smallest_kept, eps * eps * (1 - 1e-9));
  }
}

TEST(Compression, KeepFraction) {
  std::vector<double> m = {5, 1, 4, 2, 3};
  EXPECT_EQ(keep_fraction_threshold(m, 0.4), 4);  // keeps 5 and 4
  EXPECT_EQ(keep_fraction_threshold(m, 1), 1);
  EXPECT_GT(keep_fraction_threshold(m, 0), 5);
  EXPECT_THROW(keep_fraction_threshold(m, 1.5), std::invalid_argument);
}

// Greedy L1 on a smooth image with noise: the pixel error it reports is the
// real one (reconstruct and compare), under the bound, and it drops most.
TEST(Compression, GreedyL1MeetsItsBound) {
  const int n = 32;
  std::mt19937 rng(8);
  std::normal_distribution<double> noise(0, 0.5);
  std::vector<double> img(n * n);
  double l1 = 0;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) l1 += std::fabs(img[y * n + x] = 50 + 20 * std::sin(x * 0.2) * std::cos(y * 0.15) + noise(rng));
  std::vector<double> c = img;
  haar_nonstandard_decompose(c.data(), n);
  const double eps = 0.02 * l1;
  const L1Result r = greedy_l1_nonstandard_haar(c.data(), n, eps);
  EXPECT_LT(r.kept, r.total / 2);
  haar_nonstandard_reconstruct(c.data(), n);
  double err = 0;
  for (int i = 0; i < n * n; ++i) err += std::fabs(c[i] - img[i]);
  EXPECT_NEAR(err, r.error, 1e-6 * l1);
  EXPECT_LT(err, eps);
}

// A query window from a fraction of its coefficients: exactly that fraction
// of the samples it reads survive, all of them give the exact window, and
// the error shrinks as more are kept.
TEST(Compression, WindowsFromAFractionOfTheirCoefficients) {
  const int w = 256, h = 192, levels = 4;
  const BalancedScheme& scheme = BalancedScheme::of("short-quadratic");
  std::vector<float> plane(w * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) plane[y * w + x] = static_cast<float>(100 * std::sin(x * 0.05) * std::cos(y * 0.08) + ((x * 7 + y * 13) % 11));
  balanced_decompose(PlaneView<float>{plane.data(), w, w, h}, scheme, levels);
  const PlaneSource<float> src(PlaneView<const float>{plane.data(), w, w, h});
  const BandNorms norms(scheme, w, h, levels);
  RoiReconstructor<float> roi(scheme, w, h, levels);
  const RoiRequest req{3, 5, 4, 16, 16, 3};
  const std::vector<Rect> rects = roi.footprint(req, false);
  std::vector<float> exact(128 * 128), out(128 * 128);
  roi.reconstruct(src, req, PlaneView<float>{exact.data(), 128, 128, 128});
  double last = 1e300;
  for (double keep : {0.02, 0.1, 0.3, 1.0}) {
    const double tau = window_threshold(src, rects, norms, keep);
    const ThresholdedSource<float> kept(src, norms, tau);
    long long total = 0, nonzero = 0;
    for (const Rect& r : rects) {
      std::vector<float> buf(r.width * r.height);
      kept.read(r, buf.data(), r.width);
      total += static_cast<long long>(buf.size());
      for (float v : buf) nonzero += v != 0;
    }
    EXPECT_NEAR(static_cast<double>(nonzero) / total, keep, 0.01) << keep;
    roi.reconstruct(kept, req, PlaneView<float>{out.data(), 128, 128, 128});
    double err = 0;
    for (size_t i = 0; i < out.size(); ++i) err += (out[i] - exact[i]) * (out[i] - exact[i]);
    EXPECT_LT(err, last) << keep;
    last = err;
    if (keep == 1.0) {
      EXPECT_EQ(err, 0);
    }
  }
  // Band norms: the coarse image is never dropped, details get finite weights.
  EXPECT_TRUE(std::isinf(norms.weight(0, 0)));
  EXPECT_GT(norms.weight(w - 1, h - 1), 0);
  EXPECT_TRUE(std::isfinite(norms.weight(w - 1, h - 1)));
}

}  // namespace
}  // namespace lw
