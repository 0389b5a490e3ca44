#include "viewer/display_mapping.h"

#include <gtest/gtest.h>

#include <cmath>

namespace lw::viewer {
namespace {

TEST(DisplayMapping, WindowLevelGammaAndColormaps) {
  DisplaySettings d{100.f, 300.f, 1.f, "gray"};
  EXPECT_FLOAT_EQ(normalized(100.f, d), 0.f);
  EXPECT_FLOAT_EQ(normalized(200.f, d), 0.5f);
  EXPECT_FLOAT_EQ(normalized(1e9f, d), 1.f);
  d.gamma = 2;
  EXPECT_NEAR(normalized(150.f, d), 0.5f, 1e-6);  // 0.25^(1/2)
  const float v = 300.f;
  EXPECT_EQ(display_rgb(&v, 1, d), (std::array<unsigned char, 3>{255, 255, 255}));
  // matplotlib's endpoints.
  d = {0.f, 1.f, 1.f, "viridis"};
  const float lo = 0.f, hi = 1.f;
  EXPECT_EQ(display_rgb(&lo, 1, d), (std::array<unsigned char, 3>{0x44, 0x01, 0x54}));
  EXPECT_EQ(display_rgb(&hi, 1, d), (std::array<unsigned char, 3>{0xFD, 0xE7, 0x25}));
  d.colormap = "magma";
  EXPECT_EQ(display_rgb(&lo, 1, d), (std::array<unsigned char, 3>{0, 0, 4}));
  EXPECT_THROW(colormap_table("rainbow"), std::invalid_argument);
  const float rgb[3] = {0.f, 0.5f, 1.f};
  d = {0.f, 1.f, 1.f, "gray"};
  EXPECT_EQ(display_rgb(rgb, 3, d), (std::array<unsigned char, 3>{0, 128, 255}));
}

TEST(DisplayMapping, PercentilesAndHistogram) {
  std::vector<float> v;
  for (int i = 0; i <= 1000; ++i) v.push_back(static_cast<float>(i));
  v.push_back(std::nanf(""));
  EXPECT_FLOAT_EQ(percentile(v, 50), 500.f);
  EXPECT_FLOAT_EQ(percentile(v, 0.5f), 5.f);
  const std::vector<float> h = histogram(v, 0, 1000, 10);
  EXPECT_EQ(h.size(), 10u);
  float total = 0;
  for (float x : h) total += x;
  EXPECT_EQ(total, 1001.f);
}

}  // namespace
}  // namespace lw::viewer

namespace lw::viewer {
namespace {

// The viewer's batch mapping gives the bytes of display_rgb, pixel by pixel.
TEST(DisplayMapping, BatchMappingEqualsThePixelMapping) {
  std::vector<float> v;
  for (int i = 0; i < 3000; ++i) v.push_back(-20.f + i * 0.11f);
  v.push_back(std::nanf(""));
  v.push_back(1e30f);
  for (const auto& [channels, gamma, map] :
       {std::tuple{1, 1.f, "gray"}, {1, 2.2f, "viridis"}, {1, 0.5f, "magma"}, {3, 1.f, "gray"}, {3, 1.8f, "gray"}}) {
    DisplaySettings d{10.f, 300.f, gamma, map};
    const size_t n = v.size() / channels;
    std::vector<unsigned char> rgba(n * 4);
    map_to_rgba(v.data(), channels, n, d, rgba.data());
    for (size_t i = 0; i < n; ++i) {
      const auto want = display_rgb(v.data() + i * channels, channels, d);
      for (int c = 0; c < 3; ++c) ASSERT_EQ(rgba[i * 4 + c], want[c]) << map << " pixel " << i;
      ASSERT_EQ(rgba[i * 4 + 3], 255);
    }
  }
}

}  // namespace
}  // namespace lw::viewer
