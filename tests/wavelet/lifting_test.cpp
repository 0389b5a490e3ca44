// The reversible integer transform: lifting factorizations derived from the
// tables (lifting_scheme.h) and the integer engine (lifting_kernels.h).
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>

#include "tests/test_util.h"
#include "wavelet/balanced_transform.h"
#include "wavelet/error.h"
#include "wavelet/lifting_kernels.h"
#include "wavelet/lifting_scheme.h"
#include "wavelet/sizing.h"

namespace lw {
namespace {

std::vector<int32_t> random_ints(size_t n, int bits, std::mt19937& rng) {
  std::uniform_int_distribution<int32_t> u(0, (1 << bits) - 1);
  std::vector<int32_t> v(n);
  for (int32_t& x : v) x = u(rng);
  return v;
}

// The lifting steps without rounding, on a long line away from its ends,
// are exactly the filter bank: c equals the float c, d the float d over the
// detail gain (and shift).
TEST(Lifting, FactorizationIsTheFilterBank) {
  std::mt19937 rng(3);
  for (const FilterSet& f : filter_sets()) {
    const BalancedScheme& bs = BalancedScheme::of(f);
    for (int level = 1; level <= 2; ++level) {
      SCOPED_TRACE(f.name + " level " + std::to_string(level));
      const LineScheme& s = bs.level(level);
      const LiftingScheme ls = derive_lifting(f, s);
      const int n = 64;
      std::vector<double> line = test::random_plane<double>(2 * n, 1, rng, -100, 100);
      std::vector<double> c(n), d(n);
      LineKernel<double>(f, s).analyze_line(line.data(), n, c.data(), d.data());
      std::vector<double> y[2] = {std::vector<double>(n), std::vector<double>(n)};
      for (int i = 0; i < n; ++i) {
        y[0][i] = line[2 * i + ls.phase];
        y[1][i] = line[2 * i + 1 - ls.phase];
      }
      for (const LiftingStep& st : ls.steps) {
        std::vector<double> add(n, 0.0);
        for (int i = 0; i < n; ++i)
          for (const LiftingTap& t : st.taps) add[i] += t.weight * y[1 - st.target][mirror_index(i + t.offset, n, ls.ends[1 - st.target][0], ls.ends[1 - st.target][1])];
        for (int i = 0; i < n; ++i) y[st.target][i] += add[i];
      }
      for (int i = 16; i < n - 16; ++i) {
        EXPECT_NEAR(y[0][i], c[i], 1e-9);
        EXPECT_NEAR(ls.detail_gain * y[1][i], d[i - ls.detail_shift], 1e-9);
      }
      EXPECT_LE(ls.total_taps(), 12);
    }
  }
}

// 8- and 16-bit images come back bit for bit at every depth the size
// allows, for every filter set (the float32 depth limits do not apply).
TEST(Lifting, IntegerRoundTripIsExactAtEveryDepth) {
  std::mt19937 rng(5);
  for (const FilterSet& f : filter_sets()) {
    const BalancedScheme& s = BalancedScheme::of(f);
    for (int bits : {8, 16}) {
      for (int t = 0; t < 3; ++t) {
        const int L = 1 + static_cast<int>(rng() % 6);
        const int W = (s.level(L).min_coarse + static_cast<int>(rng() % 9)) << L;
        const int H = (s.level(L).min_coarse + static_cast<int>(rng() % 9)) << L;
        int most = L;  // deepest that divides the size exactly
        while (((W >> (most + 1)) << (most + 1)) == W && ((H >> (most + 1)) << (most + 1)) == H &&
               (W >> (most + 1)) >= s.level(most + 1).min_coarse && (H >> (most + 1)) >= s.level(most + 1).min_coarse)
          ++most;
        SCOPED_TRACE(f.name + " " + std::to_string(bits) + "-bit " + std::to_string(W) + "x" + std::to_string(H));
        const std::vector<int32_t> img = random_ints(static_cast<size_t>(W) * H, bits, rng);
        BalancedTransform2D<int32_t> engine(s);
        for (int levels = 1; levels <= most; ++levels) {
          std::vector<int32_t> tr = img;
          engine.decompose(test::view(tr, W, H), levels);
          engine.reconstruct(test::view(tr, W, H), levels);
          ASSERT_EQ(tr, img) << levels << " levels";
        }
      }
    }
  }
}

TEST(Lifting, OneAndThreeDimensionalRoundTrips) {
  std::mt19937 rng(7);
  for (const FilterSet& f : filter_sets()) {
    const BalancedScheme& s = BalancedScheme::of(f);
    SCOPED_TRACE(f.name);
    const int n = 8 << 4;
    std::vector<int32_t> line = random_ints(n, 16, rng), back = line;
    balanced_decompose_1d(back.data(), n, s, 4);
    balanced_reconstruct_1d(back.data(), n, s, 4);
    EXPECT_EQ(back, line);
    const int W = 8 << 2, H = 6 << 2, D = 8 << 2;
    std::vector<int32_t> vol = random_ints(static_cast<size_t>(W) * H * D, 8, rng), v = vol;
    balanced_decompose_3d(v.data(), W, H, D, s, 2, true);
    balanced_reconstruct_3d(v.data(), W, H, D, s, 2, true);
    EXPECT_EQ(v, vol);
  }
}

// Worst deviation of one 1D pass's coarse channel from exact arithmetic,
// given inputs off by at most `in`: each step adds its rounding (1/2) and
// its weights times the other channel's error.
double coarse_error_bound(const LiftingScheme& ls, double in) {
  double err[2] = {in, in};
  for (const LiftingStep& st : ls.steps) {
    double g = 0;
    for (const LiftingTap& t : st.taps) g += std::fabs(t.weight);
    err[st.target] += g * err[1 - st.target] + 0.5;
  }
  return err[0];
}

// The coarse images of the integer transform stay within the rounding
// bound of the float transform's away from the borders, at every level.
TEST(Lifting, CoarseImagesStayCloseToTheFloatTransform) {
  std::mt19937 rng(13);
  for (const FilterSet& f : filter_sets()) {
    const BalancedScheme& s = BalancedScheme::of(f);
    const int L = 4, W = 40 << L, H = 36 << L;
    std::vector<int32_t> img(static_cast<size_t>(W) * H);
    // A smooth image with edges: realistic, not the worst case.
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x)
        img[static_cast<size_t>(y) * W + x] =
            static_cast<int32_t>(128 + 80 * std::sin(x * 0.05) * std::cos(y * 0.03) + ((x / 37 + y / 29) % 2) * 40 +
                                 static_cast<int>(rng() % 7));
    std::vector<int32_t> ti = img;
    std::vector<double> tf(img.begin(), img.end());
    BalancedTransform2D<int32_t>(s).decompose(test::view(ti, W, H), L);
    BalancedTransform2D<double>(s).decompose(test::view(tf, W, H), L);
    double bound = 0;
    int margin = 0;
    const int reach = static_cast<int>(std::max(f.a.size(), f.b.size())) + 2;
    double interior = 0, border = 0;
    for (int k = 1; k <= L; ++k) {
      const LiftingScheme ls = derive_lifting(f, s.level(k));
      bound = coarse_error_bound(ls, coarse_error_bound(ls, bound));
      margin = (margin + reach + 1) / 2 + 1;
    }
    // The level-L coarse image sits in the top-left corner of both.
    const int cw = W >> L, ch = H >> L;
    for (int y = 0; y < ch; ++y)
      for (int x = 0; x < cw; ++x) {
        const double dev = std::fabs(ti[static_cast<size_t>(y) * W + x] - tf[static_cast<size_t>(y) * W + x]);
        const bool inside = x >= margin && y >= margin && x < cw - margin && y < ch - margin;
        (inside ? interior : border) = std::max(inside ? interior : border, dev);
      }
    EXPECT_LE(interior, bound) << f.name;
    std::printf("  %-22s level-%d coarse vs float: interior max %.3f (bound %.2f), border max %.2f\n", f.name.c_str(), L,
                interior, bound, border);
  }
}

TEST(Lifting, MirrorIndexStaysInside) {
  for (int n = 1; n < 9; ++n)
    for (Extension l : {Extension::kHalfSymmetric, Extension::kWholeSymmetric})
      for (Extension r : {Extension::kHalfSymmetric, Extension::kWholeSymmetric})
        for (int j = -20; j < n + 20; ++j) {
          const int m = mirror_index(j, n, l, r);
          ASSERT_TRUE(m >= 0 && m < n) << j << " " << n;
          if (j >= 0 && j < n) {
            EXPECT_EQ(m, j);
          }
        }
  EXPECT_EQ(mirror_index(-1, 5, Extension::kWholeSymmetric, Extension::kHalfSymmetric), 1);
  EXPECT_EQ(mirror_index(-1, 5, Extension::kHalfSymmetric, Extension::kHalfSymmetric), 0);
  EXPECT_EQ(mirror_index(5, 5, Extension::kHalfSymmetric, Extension::kWholeSymmetric), 3);
}

// The JPEG 2000 reversible 5/3 comes out of bior2.2's tables.
TEST(Lifting, Bior22IsTheJpeg2000FiveThree) {
  const FilterSet& f = find_filter_set("bior2.2");
  const LiftingScheme ls = derive_lifting(f, BalancedScheme::of(f).level(1));
  ASSERT_EQ(ls.steps.size(), 2u);
  EXPECT_EQ(ls.steps[0].target, 1);
  ASSERT_EQ(ls.steps[0].taps.size(), 2u);
  EXPECT_DOUBLE_EQ(ls.steps[0].taps[0].weight, -0.5);
  EXPECT_DOUBLE_EQ(ls.steps[0].taps[1].weight, -0.5);
  EXPECT_EQ(ls.steps[1].target, 0);
  EXPECT_DOUBLE_EQ(ls.steps[1].taps[0].weight, 0.25);
  EXPECT_DOUBLE_EQ(ls.steps[1].taps[1].weight, 0.25);
  EXPECT_DOUBLE_EQ(ls.detail_gain, -0.5);
}

// Damaged or extreme data: a coefficient that would leave int32 is refused
// with a WaveletError naming the way out, never wrapped around silently.
// Samples alternating between the ends of int32 make every detail about
// 2^32, for every filter set; data in the 8/16-bit range passes.
TEST(Lifting, IntegerOverflowIsRefused) {
  for (const FilterSet& f : filter_sets()) {
    const BalancedScheme& s = BalancedScheme::of(f);
    SCOPED_TRACE(f.name);
    const int n = 16;
    std::vector<int32_t> line(2 * n), c(n), d(n);
    for (int i = 0; i < 2 * n; ++i) line[i] = (i % 2) ? INT32_MAX : INT32_MIN;
    const IntegerLineKernel k(f, s.level(1));
    try {
      k.analyze_line(line.data(), n, c.data(), d.data());
      ADD_FAILURE() << "no refusal";
    } catch (const WaveletError& e) {
      EXPECT_NE(std::string(e.what()).find("32-bit range"), std::string::npos) << e.what();
    }
    for (int i = 0; i < 2 * n; ++i) line[i] = (i % 2) ? 65535 : 0;
    EXPECT_NO_THROW(k.analyze_line(line.data(), n, c.data(), d.data()));
  }
}

}  // namespace
}  // namespace lw
