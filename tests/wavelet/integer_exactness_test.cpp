#include "wavelet/integer_exactness.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/test_util.h"
#include "wavelet/balanced_transform.h"
#include "wavelet/error.h"

namespace lw {
namespace {

// Every 8- and 16-bit pixel comes back bit for bit after rounding, for every
// filter set, at the deepest depth it accepts (capped at 9, where the
// coarse image is 2^-9 of a side and the 16-bit limits of the high-gain sets
// start to matter; tools/measure_integer_exactness covers 11), on
// full-range noise.
TEST(IntegerExactness, RoundTripWithinLimits) {
  constexpr int kMaxLevels = 9;
  std::mt19937 rng(31);
  for (const FilterSet& f : filter_sets()) {
    const BalancedScheme& s = BalancedScheme::of(f);
    for (int bits : {8, 16}) {
      const int limit = exact_levels_limit(f, bits);
      const int levels = limit < 0 ? kMaxLevels : std::min(limit, kMaxLevels);
      const int extra = static_cast<int>(rng() % 3);  // a random width, but the smallest at 8 and 9 levels
      const int w = (s.level(levels).min_coarse + 1 + (levels > 7 ? 0 : extra)) << levels;
      const int h = (s.level(levels).min_coarse + 1) << levels;
      const float top = static_cast<float>((1 << bits) - 1);
      std::vector<float> img(static_cast<size_t>(w) * h);
      for (size_t i = 0; i < img.size(); ++i) img[i] = (i % 3 == 0) ? static_cast<float>(rng() % (1u << bits)) : ((rng() & 1) ? top : 0.f);
      const std::vector<float> orig = img;
      balanced_decompose(test::view(img, w, h), s, levels);
      balanced_reconstruct(test::view(img, w, h), s, levels);
      for (size_t i = 0; i < img.size(); ++i)
        ASSERT_EQ(std::nearbyint(img[i]), orig[i]) << f.name << " " << bits << "-bit L=" << levels << " at " << i;
    }
  }
}

TEST(IntegerExactness, RefusesBeyondTheLimit) {
  const FilterSet& f = find_filter_set("short-cubic");
  EXPECT_NO_THROW(check_integer_exactness(f, 16, exact_levels_limit(f, 16)));
  EXPECT_THROW(check_integer_exactness(f, 16, exact_levels_limit(f, 16) + 1), WaveletError);
  EXPECT_NO_THROW(check_integer_exactness(find_filter_set("short-quadratic"), 16, 15));
}

}  // namespace
}  // namespace lw
