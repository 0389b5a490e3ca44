#include "wavelet/streaming_lifting.h"

#include <gtest/gtest.h>

#include <cstdint>

#include "tests/test_util.h"
#include "wavelet/balanced_transform.h"

namespace lw {
namespace {

// Row by row gives exactly the in-memory integer transform, every sample
// emitted once, for every filter set and random sizes and depths.
TEST(StreamingLifting, EqualsInMemoryIntegerTransform) {
  std::mt19937 rng(43);
  for (const FilterSet& f : filter_sets()) {
    const BalancedScheme& s = BalancedScheme::of(f);
    for (int t = 0; t < 4; ++t) {
      const int L = 1 + static_cast<int>(rng() % 5);
      const int W = (s.level(L).min_coarse + static_cast<int>(rng() % 9)) << L;
      const int H = (s.level(L).min_coarse + static_cast<int>(rng() % 9)) << L;
      std::vector<int32_t> img(static_cast<size_t>(W) * H);
      for (int32_t& v : img) v = static_cast<int32_t>(rng() % 65536);
      std::vector<int32_t> want = img;
      BalancedTransform2D<int32_t>(s, {1}).decompose(test::view(want, W, H), L);
      std::vector<int32_t> got(img.size(), INT32_MIN);
      std::vector<int> hits(img.size(), 0);
      IntegerStreamingDecomposer sd(s, W, H, L, [&](int y, int x, int w, const int32_t* v) {
        for (int i = 0; i < w; ++i) {
          got[static_cast<size_t>(y) * W + x + i] = v[i];
          hits[static_cast<size_t>(y) * W + x + i]++;
        }
      });
      for (int y = 0; y < H; ++y) {
        EXPECT_FALSE(sd.done());
        sd.push_row(img.data() + static_cast<size_t>(y) * W);
      }
      EXPECT_TRUE(sd.done());
      EXPECT_EQ(hits, std::vector<int>(img.size(), 1)) << f.name;
      EXPECT_EQ(got, want) << f.name << " " << W << "x" << H << " L=" << L;
    }
  }
}

}  // namespace
}  // namespace lw
