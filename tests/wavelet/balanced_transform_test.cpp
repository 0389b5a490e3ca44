#include "wavelet/balanced_transform.h"

#include <gtest/gtest.h>

#include "tests/test_util.h"
#include "wavelet/balanced_scheme.h"
#include "wavelet/dense_matrix.h"
#include "wavelet/error.h"
#include "wavelet/sizing.h"

namespace lw {
namespace {

// Random size for `levels` levels of filter set s: m * 2^L with m from the
// scheme's minimum up to a few dozen.
int random_size(const BalancedScheme& s, int levels, std::mt19937& rng, int spread = 24) {
  return (s.level(levels).min_coarse + static_cast<int>(rng() % spread)) << levels;
}

// float32 rounding grows with the analysis gain: the high-gain sets
// (short-cubic, rbior3.1, ...) hold 1e-5 only as deep as they keep 16-bit
// integers exact (worst error <= 0.25 / 65535 = 4e-6 relative there).
template <class T>
void sweep_perfect_reconstruction(double tolerance, int cases_per_filter) {
  std::mt19937 rng(11);
  for (const FilterSet& f : filter_sets()) {
    const BalancedScheme& s = BalancedScheme::of(f);
    const int deepest = (sizeof(T) == 4 && f.exact_levels_16bit >= 0) ? std::min(5, f.exact_levels_16bit) : 5;
    for (int t = 0; t < cases_per_filter; ++t) {
      const int levels = 1 + static_cast<int>(rng() % deepest);
      const int w = random_size(s, levels, rng), h = random_size(s, levels, rng);
      std::vector<T> img = test::random_plane<T>(w, h, rng, -100, 100);
      const std::vector<T> orig = img;
      BalancedTransform2D<T> engine(s, {1 + static_cast<int>(rng() % 2)});
      engine.decompose(test::view(img, w, h), levels);
      engine.reconstruct(test::view(img, w, h), levels);
      ASSERT_LE(test::max_abs_diff(img, orig), tolerance * test::max_abs(orig))
          << f.name << " " << w << "x" << h << " L=" << levels;
    }
  }
}

TEST(BalancedTransform, PerfectReconstructionFloat64) { sweep_perfect_reconstruction<double>(1e-12, 12); }
TEST(BalancedTransform, PerfectReconstructionFloat32) { sweep_perfect_reconstruction<float>(1e-5, 12); }

// Deep transforms: every level the size allows.
TEST(BalancedTransform, PerfectReconstructionAtMaximumDepth) {
  std::mt19937 rng(5);
  for (const FilterSet& f : filter_sets()) {
    const BalancedScheme& s = BalancedScheme::of(f);
    const int w = 256, h = 128;
    const int levels = max_levels(w, h, s);
    std::vector<double> img = test::random_plane<double>(w, h, rng);
    const std::vector<double> orig = img;
    balanced_decompose(test::view(img, w, h), s, levels);
    balanced_reconstruct(test::view(img, w, h), s, levels);
    EXPECT_LE(test::max_abs_diff(img, orig), 1e-12 * test::max_abs(orig)) << f.name << " L=" << levels;
  }
}

// Balanced: L levels of a W x H image leave a (W>>L) x (H>>L) coarse image
// that is exactly the level-L approximation: the seed's analysis matrix of
// each level (balanced_scheme.h, rows 0..n-1 give C) applied to the rows and
// then the columns of the previous level's coarse image, on random data
// (a constant image would pass for any filter with unit sum).
std::vector<double> coarse_by_matrices(std::vector<double> img, int w, int h, const BalancedScheme& s, int levels) {
  for (int k = 1; k <= levels; ++k) {
    bool ok_w = false, ok_h = false;
    const DenseMatrix aw = analysis_matrix(s.filters(), s.level(k), w / 2, &ok_w);
    const DenseMatrix ah = analysis_matrix(s.filters(), s.level(k), h / 2, &ok_h);
    EXPECT_TRUE(ok_w && ok_h);
    std::vector<double> rows(static_cast<size_t>(w / 2) * h, 0.0), out(static_cast<size_t>(w / 2) * (h / 2), 0.0);
    for (int y = 0; y < h; ++y)
      for (int i = 0; i < w / 2; ++i)
        for (int x = 0; x < w; ++x) rows[y * (w / 2) + i] += aw(i, x) * img[y * w + x];
    for (int j = 0; j < h / 2; ++j)
      for (int y = 0; y < h; ++y)
        for (int i = 0; i < w / 2; ++i) out[j * (w / 2) + i] += ah(j, y) * rows[y * (w / 2) + i];
    img = out;
    w /= 2;
    h /= 2;
  }
  return img;
}

TEST(BalancedTransform, CoarseQuadrantIsTheLevelApproximation) {
  std::mt19937 rng(3);
  for (const char* name : {"short-quadratic", "cubic-inverse-powers", "bior2.2"}) {
    const BalancedScheme& s = BalancedScheme::of(name);
    const int w = 64, h = 48, levels = 3;
    const std::vector<double> orig = test::random_plane<double>(w, h, rng);
    const std::vector<double> want = coarse_by_matrices(orig, w, h, s, levels);
    std::vector<double> img = orig;
    balanced_decompose(test::view(img, w, h), s, levels);
    for (int y = 0; y < (h >> levels); ++y)
      for (int x = 0; x < (w >> levels); ++x)
        ASSERT_NEAR(img[y * w + x], want[y * (w >> levels) + x], 1e-12) << name << " " << x << "," << y;
  }
}

// Threads are an option, never part of the maths: bit-identical results.
TEST(BalancedTransform, ThreadCountDoesNotChangeResults) {
  std::mt19937 rng(9);
  const BalancedScheme& s = BalancedScheme::of("optimal-cubic");
  const int w = 8 << 4, h = 12 << 4;
  const std::vector<float> orig = test::random_plane<float>(w, h, rng);
  std::vector<float> one = orig, two = orig;
  balanced_decompose(test::view(one, w, h), s, 4, {1});
  balanced_decompose(test::view(two, w, h), s, 4, {2});
  EXPECT_EQ(one, two);
}

// Primer part 1 section 2.1: [9 7 3 5] -> [6 2 1 -1] with unnormalised Haar.
TEST(BalancedTransform, PrimerHaarExample1D) {
  std::vector<double> v = {9, 7, 3, 5};
  const BalancedScheme& haar = BalancedScheme::of("haar");
  balanced_decompose_1d(v.data(), 4, haar, 2);
  EXPECT_EQ(v, (std::vector<double>{6, 2, 1, -1}));
  balanced_reconstruct_1d(v.data(), 4, haar, 2);
  EXPECT_EQ(v, (std::vector<double>{9, 7, 3, 5}));
}

TEST(BalancedTransform, OneDimensionalSweep) {
  std::mt19937 rng(21);
  for (const FilterSet& f : filter_sets()) {
    const BalancedScheme& s = BalancedScheme::of(f);
    for (int t = 0; t < 10; ++t) {
      const int levels = 1 + static_cast<int>(rng() % 6);
      const int n = random_size(s, levels, rng, 40);
      std::vector<double> v = test::random_plane<double>(n, 1, rng);
      const std::vector<double> orig = v;
      balanced_decompose_1d(v.data(), n, s, levels);
      balanced_reconstruct_1d(v.data(), n, s, levels);
      EXPECT_LE(test::max_abs_diff(v, orig), 1e-12) << f.name << " n=" << n;
    }
  }
}

TEST(BalancedTransform, VolumesWithAndWithoutDepthwise) {
  std::mt19937 rng(4);
  for (const char* name : {"short-quadratic", "cubic-inverse-powers", "d4"}) {
    const BalancedScheme& s = BalancedScheme::of(name);
    for (bool depthwise : {false, true}) {
      const int w = 6 << 2, h = 5 << 2, d = 4 << 2;
      std::vector<double> vol = test::random_plane<double>(w * h, d, rng);
      const std::vector<double> orig = vol;
      balanced_decompose_3d(vol.data(), w, h, d, s, 2, depthwise);
      balanced_reconstruct_3d(vol.data(), w, h, d, s, 2, depthwise);
      EXPECT_LE(test::max_abs_diff(vol, orig), 1e-12) << name << " depthwise=" << depthwise;
    }
  }
  // Without depthwise, each slice is its own 2D transform.
  const BalancedScheme& s = BalancedScheme::of("short-quadratic");
  const int w = 16, h = 16, d = 3;
  std::vector<double> vol = test::random_plane<double>(w * h, d, rng);
  std::vector<double> slice1(vol.begin() + w * h, vol.begin() + 2 * w * h);
  balanced_decompose_3d(vol.data(), w, h, d, s, 2, false);
  balanced_decompose(test::view(slice1, w, h), s, 2);
  EXPECT_EQ(std::vector<double>(vol.begin() + w * h, vol.begin() + 2 * w * h), slice1);
}

TEST(BalancedTransform, RejectsSizesThatDoNotFit) {
  std::vector<float> img(100 * 64);
  const BalancedScheme& s = BalancedScheme::of("short-quadratic");
  EXPECT_THROW(balanced_decompose(PlaneView<float>{img.data(), 100, 100, 64}, s, 3), WaveletError);  // 100 % 8
  EXPECT_THROW(balanced_decompose(PlaneView<float>{img.data(), 64, 64, 64}, s, 7), WaveletError);    // 64 >> 7 = 0
}

}  // namespace
}  // namespace lw
