#include "wavelet/sizing.h"

#include <gtest/gtest.h>

#include "wavelet/error.h"

namespace lw {
namespace {

TEST(Sizing, PaddedLength) {
  EXPECT_EQ(padded_length(100, 3), 104);
  EXPECT_EQ(padded_length(64, 6), 64);
  EXPECT_EQ(padded_length(1, 0), 1);
}

TEST(Sizing, MaxLevels) {
  const BalancedScheme& q = BalancedScheme::of("short-quadratic");  // min coarse 1
  const BalancedScheme& c = BalancedScheme::of("cubic-inverse-powers");  // min coarse 2
  EXPECT_EQ(max_levels(8192, q), 13);
  EXPECT_EQ(max_levels(8192, c), 12);
  EXPECT_EQ(max_levels(1, q), 0);
  EXPECT_EQ(max_levels(1528, 1056, q), 10);
  for (int n = 1; n < 300; ++n) {
    const int L = max_levels(n, c);
    EXPECT_LE(1 << L, n);
    if (L > 0) {
      EXPECT_GE(padded_length(n, L) >> L, c.level(L).min_coarse);
    }
  }
}

TEST(Sizing, CheckLevels) {
  const BalancedScheme& q = BalancedScheme::of("short-quadratic");
  EXPECT_NO_THROW(check_levels(64, 32, 5, q, "test"));
  EXPECT_THROW(check_levels(64, 32, 6, q, "test"), WaveletError);
  EXPECT_THROW(check_levels(0, 32, 1, q, "test"), WaveletError);
}

}  // namespace
}  // namespace lw
