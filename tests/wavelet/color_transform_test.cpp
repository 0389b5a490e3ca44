#include "wavelet/color_transform.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <vector>

namespace lw {
namespace {

// Both transforms give back every 8- and 16-bit colour exactly, and the
// JPEG 2000 RCT has its textbook values.
TEST(ColorTransform, RoundTripsExactly) {
  std::mt19937 rng(2);
  for (ColorTransform c : {ColorTransform::kRct, ColorTransform::kYCoCgR, ColorTransform::kNone})
    for (int bits : {8, 16}) {
      const size_t n = 20000;
      std::vector<int32_t> r(n), g(n), b(n);
      for (size_t i = 0; i < n; ++i) {
        r[i] = static_cast<int32_t>(rng() % (1u << bits));
        g[i] = static_cast<int32_t>(rng() % (1u << bits));
        b[i] = static_cast<int32_t>(rng() % (1u << bits));
      }
      r[0] = g[0] = b[0] = 0;
      r[1] = g[1] = b[1] = (1 << bits) - 1;
      std::vector<int32_t> R = r, G = g, B = b;
      forward_color(c, R.data(), G.data(), B.data(), n);
      inverse_color(c, R.data(), G.data(), B.data(), n);
      EXPECT_EQ(R, r);
      EXPECT_EQ(G, g);
      EXPECT_EQ(B, b);
    }
  int32_t r = 200, g = 100, b = 50;
  forward_color(ColorTransform::kRct, &r, &g, &b, 1);
  EXPECT_EQ(r, (200 + 200 + 50) / 4);
  EXPECT_EQ(g, 50 - 100);
  EXPECT_EQ(b, 200 - 100);
}

// Damaged data (anything in int32) must not overflow: no UB under UBSan
// (the sanitizer build is what checks this loop; any value out is fine).
// Within the range real data and its coefficients take (well past 16 bits),
// both transforms are exact round trips either way round.
TEST(ColorTransform, ExtremeValuesDoNotOverflow) {
  const std::vector<int32_t> in_range = {-(1 << 24), -65535, -257, -1, 0, 1, 2, 3, 255, 256, 65535, (1 << 24) - 1};
  for (ColorTransform c : {ColorTransform::kRct, ColorTransform::kYCoCgR})
    for (int32_t r0 : in_range)
      for (int32_t g0 : in_range)
        for (int32_t b0 : in_range) {
          int32_t r = r0, g = g0, b = b0;
          forward_color(c, &r, &g, &b, 1);
          inverse_color(c, &r, &g, &b, 1);
          ASSERT_EQ(r, r0) << static_cast<int>(c) << " " << r0 << "," << g0 << "," << b0;
          ASSERT_EQ(g, g0) << static_cast<int>(c) << " " << r0 << "," << g0 << "," << b0;
          ASSERT_EQ(b, b0) << static_cast<int>(c) << " " << r0 << "," << g0 << "," << b0;
          inverse_color(c, &r, &g, &b, 1);
          forward_color(c, &r, &g, &b, 1);
          ASSERT_EQ(r, r0);
          ASSERT_EQ(g, g0);
          ASSERT_EQ(b, b0);
        }
  std::vector<int32_t> v = {INT32_MIN, INT32_MAX, -1, 0};
  for (ColorTransform c : {ColorTransform::kRct, ColorTransform::kYCoCgR})
    for (int32_t a : v)
      for (int32_t x : v) {
        int32_t r = a, g = x, b = a;
        inverse_color(c, &r, &g, &b, 1);
        forward_color(c, &r, &g, &b, 1);
      }
  EXPECT_EQ(parse_color_transform("rct"), ColorTransform::kRct);
  EXPECT_THROW(parse_color_transform("hsv"), std::invalid_argument);
}

}  // namespace
}  // namespace lw
