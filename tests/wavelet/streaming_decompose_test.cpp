// Both streaming decomposers, float (streaming_decompose.h) and integer
// (streaming_lifting.h), as one typed test: row by row gives exactly the
// in-memory transform of the same engine.
#include "wavelet/streaming_decompose.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

#include "tests/test_util.h"
#include "wavelet/balanced_transform.h"
#include "wavelet/streaming_lifting.h"

namespace lw {
namespace {

template <class T>
struct StreamerOf {
  using type = StreamingDecomposer;
};
template <>
struct StreamerOf<int32_t> {
  using type = IntegerStreamingDecomposer;
};

template <class T>
class Streaming : public ::testing::Test {};
using SampleTypes = ::testing::Types<float, int32_t>;
TYPED_TEST_SUITE(Streaming, SampleTypes);

// Row by row gives exactly the in-memory transform, every sample emitted
// once, for every filter set and random sizes and depths.
TYPED_TEST(Streaming, EqualsInMemoryTransform) {
  using T = TypeParam;
  std::mt19937 rng(41);
  for (const FilterSet& f : filter_sets()) {
    const BalancedScheme& s = BalancedScheme::of(f);
    for (int t = 0; t < 3; ++t) {
      const int L = 1 + static_cast<int>(rng() % 5);
      const int W = (s.level(L).min_coarse + static_cast<int>(rng() % 9)) << L;
      const int H = (s.level(L).min_coarse + static_cast<int>(rng() % 9)) << L;
      const std::vector<T> img = test::engine_samples<T>(W, H, rng);
      std::vector<T> want = img;
      BalancedTransform2D<T>(s, {1}).decompose(test::view(want, W, H), L);
      std::vector<T> got(img.size(), std::numeric_limits<T>::lowest());
      std::vector<int> hits(img.size(), 0);
      typename StreamerOf<T>::type sd(s, W, H, L, [&](int y, int x, int w, const T* v) {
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

// A band of a distributed build: started at a later level (on that
// level's coarse image) and a later row, pushed a run of rows only, every
// sample a decomposer emits is the whole-image transform's, for every
// filter set, random sizes, depths, first levels and row ranges; and with
// every row from 0 it emits everything.
TYPED_TEST(Streaming, BandEqualsWholeImage) {
  using T = TypeParam;
  std::mt19937 rng(43);
  for (const FilterSet& f : filter_sets()) {
    const BalancedScheme& s = BalancedScheme::of(f);
    for (int t = 0; t < 4; ++t) {
      const int L = 2 + static_cast<int>(rng() % 4);
      const int W = (s.level(L).min_coarse + static_cast<int>(rng() % 9)) << L;
      const int H = (s.level(L).min_coarse + static_cast<int>(rng() % 9)) << L;
      const std::vector<T> img = test::engine_samples<T>(W, H, rng);
      const int fl = 1 + static_cast<int>(rng() % L), levels = 1 + static_cast<int>(rng() % (L - fl + 1));
      std::vector<T> coarse = img, want = img;
      if (fl > 1) BalancedTransform2D<T>(s, {1}).decompose(test::view(coarse, W, H), fl - 1);
      BalancedTransform2D<T>(s, {1}).decompose(test::view(want, W, H), fl - 1 + levels);
      const int w = W >> (fl - 1), h = H >> (fl - 1);
      const int r0 = t == 0 ? 0 : static_cast<int>(rng() % h);
      const int r1 = t == 0 ? h : r0 + static_cast<int>(rng() % (h - r0 + 1));
      long long emitted = 0, wrong = 0;
      typename StreamerOf<T>::type sd(
          s, w, h, levels,
          [&](int y, int x, int n, const T* v) {
            for (int i = 0; i < n; ++i) wrong += v[i] != want[static_cast<size_t>(y) * W + x + i];
            emitted += n;
          },
          fl, r0);
      for (int y = r0; y < r1; ++y) sd.push_row(coarse.data() + static_cast<size_t>(y) * W);
      EXPECT_EQ(wrong, 0) << f.name << " " << W << "x" << H << " levels " << fl << ".." << fl + levels - 1 << " rows "
                          << r0 << "-" << r1;
      if (t == 0) {
        EXPECT_TRUE(sd.done());
        EXPECT_EQ(emitted, static_cast<long long>(w) * h) << f.name;
      }
    }
  }
}

}  // namespace
}  // namespace lw
