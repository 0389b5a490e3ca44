#include "wavelet/layouts.h"

#include <gtest/gtest.h>

#include "tests/test_util.h"
#include "wavelet/error.h"

namespace lw {
namespace {

// Primer part 1, section 3.1 with Haar on a 4x4 image: the standard
// decomposition is the 1D transform of every row, then of every column.
TEST(Layouts, StandardIsRowsThenColumns) {
  const BalancedScheme& haar = BalancedScheme::of("haar");
  std::vector<double> img = {9, 7, 3, 5,  1, 3, 5, 7,  2, 2, 2, 2,  8, 0, 4, 4};
  std::vector<double> want = img;
  for (int y = 0; y < 4; ++y) balanced_decompose_1d(want.data() + 4 * y, 4, haar, 2);
  for (int x = 0; x < 4; ++x) {
    double col[4] = {want[x], want[4 + x], want[8 + x], want[12 + x]};
    balanced_decompose_1d(col, 4, haar, 2);
    for (int y = 0; y < 4; ++y) want[4 * y + x] = col[y];
  }
  EXPECT_EQ(want[0], (9 + 7 + 3 + 5 + 1 + 3 + 5 + 7 + 2 * 4 + 8 + 0 + 4 + 4) / 16.0);  // the overall average
  // Rows give [6 2 1 -1], [4 -2 -1 -1], [2 0 0 0], [4 0 4 0]; column 1 averages to 0.
  EXPECT_EQ(want[1], (2 - 2 + 0 + 0) / 4.0);
  decompose(test::view(img, 4, 4), haar, 2, Layout::kStandard);
  EXPECT_EQ(img, want);
}

// Nonstandard: one row step and one column step per level, recursing on the
// average quadrant.
TEST(Layouts, NonstandardOneLevelOnHaar) {
  const BalancedScheme& haar = BalancedScheme::of("haar");
  std::vector<double> img = {9, 7, 3, 5,  1, 3, 5, 7,  2, 2, 2, 2,  8, 0, 4, 4};
  decompose(test::view(img, 4, 4), haar, 1, Layout::kNonstandard);
  // Top-left: averages of 2x2 blocks.
  EXPECT_EQ(img[0], (9 + 7 + 1 + 3) / 4.0);
  EXPECT_EQ(img[1], (3 + 5 + 5 + 7) / 4.0);
  EXPECT_EQ(img[4], (2 + 2 + 8 + 0) / 4.0);
  // Top-right: row differences averaged vertically ((9-7)/2 + (1-3)/2) / 2.
  EXPECT_EQ(img[2], ((9 - 7) / 2.0 + (1 - 3) / 2.0) / 2.0);
  // Bottom-left: column differences of the row averages.
  EXPECT_EQ(img[8], ((9 + 7) / 2.0 - (1 + 3) / 2.0) / 2.0);
}

TEST(Layouts, PerfectReconstructionAllLayouts) {
  std::mt19937 rng(8);
  for (Layout layout : {Layout::kBalanced, Layout::kStandard, Layout::kNonstandard})
    for (const FilterSet& f : filter_sets()) {
      const BalancedScheme& s = BalancedScheme::of(f);
      const int levels = 1 + static_cast<int>(rng() % 4);
      const int w = (2 + static_cast<int>(rng() % 9)) << levels, h = (2 + static_cast<int>(rng() % 9)) << levels;
      std::vector<double> img = test::random_plane<double>(w, h, rng);
      const std::vector<double> orig = img;
      decompose(test::view(img, w, h), s, levels, layout);
      reconstruct(test::view(img, w, h), s, levels, 0, layout);
      EXPECT_LE(test::max_abs_diff(img, orig), 1e-12) << f.name << " " << layout_name(layout);
    }
}

// Stopping at level K leaves the level-K approximation, which for every
// layout is the 2D low-pass of the image: the same top-left samples for all
// three layouts, and the balanced layout's own coarse image, on random data
// (a constant would pass for any filter with unit sum).
TEST(Layouts, PartialReconstructionGivesApproximation) {
  std::mt19937 rng(11);
  const BalancedScheme& s = BalancedScheme::of("bior2.2");
  const std::vector<double> orig = test::random_plane<double>(32, 32, rng);
  std::vector<double> coarse = orig;
  decompose(test::view(coarse, 32, 32), s, 1, Layout::kBalanced);
  for (Layout layout : {Layout::kBalanced, Layout::kStandard, Layout::kNonstandard}) {
    std::vector<double> img = orig;
    decompose(test::view(img, 32, 32), s, 3, layout);
    reconstruct(test::view(img, 32, 32), s, 3, 1, layout);
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x)
        ASSERT_NEAR(img[y * 32 + x], coarse[y * 32 + x], 1e-12) << layout_name(layout) << " " << x << "," << y;
  }
}

TEST(Layouts, Names) {
  EXPECT_EQ(parse_layout("nonstandard"), Layout::kNonstandard);
  EXPECT_THROW(parse_layout("diagonal"), WaveletError);
}

}  // namespace
}  // namespace lw
