// The streaming standard and nonstandard decompositions give exactly (bit
// for bit) decompose()'s in-memory result, every sample once.
#include "wavelet/layout_streaming_decompose.h"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>

#include "tests/test_util.h"
#include "wavelet/error.h"
#include "wavelet/sizing.h"

namespace lw {
namespace {

// Row by row into the layout; hits counts the samples each place got.
std::vector<float> stream(const std::vector<float>& img, const BalancedScheme& s, Layout layout, int W, int H, int L,
                          std::vector<int>* hits) {
  std::vector<float> got(img.size(), std::numeric_limits<float>::lowest());
  hits->assign(img.size(), 0);
  LayoutStreamingDecomposer sd(s, layout, W, H, L, [&](int y, int x, int w, const float* v) {
    ASSERT_GE(x, 0);
    ASSERT_LE(x + w, W);
    for (int i = 0; i < w; ++i) {
      got[static_cast<size_t>(y) * W + x + i] = v[i];
      (*hits)[static_cast<size_t>(y) * W + x + i]++;
    }
  });
  for (int y = 0; y < H; ++y) {
    EXPECT_FALSE(sd.done());
    sd.push_row(img.data() + static_cast<size_t>(y) * W);
  }
  EXPECT_TRUE(sd.done());
  return got;
}

// Every filter set, both layouts, random sizes and depths: the same bytes
// (memcmp, so -0 and NaN payloads count too) as the in-memory transform.
TEST(LayoutStreaming, EqualsInMemoryDecompose) {
  std::mt19937 rng(20);
  for (const FilterSet& f : filter_sets()) {
    const BalancedScheme& s = BalancedScheme::of(f);
    for (Layout layout : {Layout::kStandard, Layout::kNonstandard})
      for (int t = 0; t < 4; ++t) {
        const int L = 1 + static_cast<int>(rng() % 5);
        const int W = (s.level(L).min_coarse + static_cast<int>(rng() % 9)) << L;
        const int H = (s.level(L).min_coarse + static_cast<int>(rng() % 9)) << L;
        const std::vector<float> img = test::engine_samples<float>(W, H, rng);
        std::vector<float> want = img;
        decompose(test::view(want, W, H), s, L, layout, {1});
        std::vector<int> hits;
        const std::vector<float> got = stream(img, s, layout, W, H, L, &hits);
        EXPECT_EQ(hits, std::vector<int>(img.size(), 1)) << f.name << " " << layout_name(layout);
        EXPECT_EQ(std::memcmp(got.data(), want.data(), sizeof(float) * got.size()), 0)
            << f.name << " " << layout_name(layout) << " " << W << "x" << H << " L=" << L;
      }
  }
}

// Tall and wide extremes: one level on a 2-row-coarse image, the deepest
// depth the size allows.
TEST(LayoutStreaming, ExtremeShapes) {
  std::mt19937 rng(7);
  const BalancedScheme& s = BalancedScheme::of(default_filter_name());
  for (Layout layout : {Layout::kStandard, Layout::kNonstandard})
    for (auto [w, h] : {std::pair<int, int>{512, 16}, {16, 512}, {64, 64}}) {
      const int L = max_levels(w, h, s);
      const std::vector<float> img = test::engine_samples<float>(w, h, rng);
      std::vector<float> want = img;
      decompose(test::view(want, w, h), s, L, layout, {1});
      std::vector<int> hits;
      EXPECT_EQ(stream(img, s, layout, w, h, L, &hits), want) << w << "x" << h << " L=" << L;
    }
}

TEST(LayoutStreaming, RefusesBalancedAndTooManyLevels) {
  const BalancedScheme& s = BalancedScheme::of("haar");
  const auto sink = [](int, int, int, const float*) {};
  EXPECT_THROW(LayoutStreamingDecomposer(s, Layout::kBalanced, 64, 64, 2, sink), WaveletError);
  EXPECT_THROW(LayoutStreamingDecomposer(s, Layout::kStandard, 64, 64, 9, sink), WaveletError);
}

}  // namespace
}  // namespace lw
