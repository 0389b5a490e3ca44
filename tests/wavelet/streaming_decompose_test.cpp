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

}  // namespace
}  // namespace lw
