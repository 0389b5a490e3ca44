#include "wavelet/streaming_decompose.h"

#include <gtest/gtest.h>

#include "tests/test_util.h"
#include "wavelet/balanced_transform.h"

namespace lw {
namespace {

// Row by row gives exactly the in-memory transform, every sample emitted once.
TEST(StreamingDecompose, EqualsInMemoryTransform) {
  std::mt19937 rng(41);
  for (const FilterSet& f : filter_sets()) {
    const BalancedScheme& s = BalancedScheme::of(f);
    for (int t = 0; t < 3; ++t) {
      const int L = 1 + static_cast<int>(rng() % 5);
      const int W = (s.level(L).min_coarse + static_cast<int>(rng() % 9)) << L;
      const int H = (s.level(L).min_coarse + static_cast<int>(rng() % 9)) << L;
      const std::vector<float> img = test::random_plane<float>(W, H, rng, 0, 255);
      std::vector<float> want = img;
      balanced_decompose(test::view(want, W, H), s, L, {1});
      std::vector<float> got(img.size(), -1e30f);
      std::vector<int> hits(img.size(), 0);
      StreamingDecomposer sd(s, W, H, L, [&](int y, int x, int w, const float* v) {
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
