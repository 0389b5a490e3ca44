#include "viewer/display_mapping.h"

#include <gtest/gtest.h>

#include <cmath>

namespace lw::viewer {
namespace {

DisplaySettings settings(float low, float high, float gamma, const std::string& colormap) {
  DisplaySettings d;
  d.low = low, d.high = high, d.gamma = gamma, d.colormap = colormap;
  return d;
}

TEST(DisplayMapping, WindowLevelGammaAndColormaps) {
  DisplaySettings d = settings(100.f, 300.f, 1.f, "gray");
  EXPECT_FLOAT_EQ(normalized(100.f, d), 0.f);
  EXPECT_FLOAT_EQ(normalized(200.f, d), 0.5f);
  EXPECT_FLOAT_EQ(normalized(1e9f, d), 1.f);
  d.gamma = 2;
  EXPECT_NEAR(normalized(150.f, d), 0.5f, 1e-6);  // 0.25^(1/2)
  const float v = 300.f;
  EXPECT_EQ(display_rgb(&v, 1, d), (std::array<unsigned char, 3>{255, 255, 255}));
  // matplotlib's endpoints.
  d = settings(0.f, 1.f, 1.f, "viridis");
  const float lo = 0.f, hi = 1.f;
  EXPECT_EQ(display_rgb(&lo, 1, d), (std::array<unsigned char, 3>{0x44, 0x01, 0x54}));
  EXPECT_EQ(display_rgb(&hi, 1, d), (std::array<unsigned char, 3>{0xFD, 0xE7, 0x25}));
  d.colormap = "magma";
  EXPECT_EQ(display_rgb(&lo, 1, d), (std::array<unsigned char, 3>{0, 0, 4}));
  EXPECT_THROW(colormap_table("rainbow"), std::invalid_argument);
  const float rgb[3] = {0.f, 0.5f, 1.f};
  d = settings(0.f, 1.f, 1.f, "gray");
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


// Any channel, or any three as RGB, of a six-channel pixel.
TEST(DisplayMapping, PickedChannels) {
  const float v[6] = {0.f, 51.f, 102.f, 153.f, 204.f, 255.f};
  DisplaySettings d = settings(0.f, 255.f, 1.f, "gray");
  EXPECT_EQ(display_rgb(v, 6, d), (std::array<unsigned char, 3>{0, 51, 102}));  // default: the first three
  d.channels = {4, 2, 1};
  EXPECT_EQ(display_rgb(v, 6, d), (std::array<unsigned char, 3>{204, 102, 51}));
  d.channels = {3};
  EXPECT_EQ(display_rgb(v, 6, d), (std::array<unsigned char, 3>{153, 153, 153}));
  EXPECT_EQ(shown_channels(d, 6), std::vector<int>{3});
  EXPECT_EQ(shown_channels(d, 2), std::vector<int>{0});  // out of range: the default
  d.channels = {};
  EXPECT_EQ(shown_channels(d, 2), std::vector<int>{0});
  EXPECT_EQ(parse_channels("4,2,1"), (std::vector<int>{4, 2, 1}));
  EXPECT_EQ(parse_channels("3"), std::vector<int>{3});
  EXPECT_EQ(format_channels({4, 2, 1}), "4,2,1");
  for (const char* bad : {"", "1,2", "a", "1,,2", "-1", "1,2,3,4", "2x"}) EXPECT_THROW(parse_channels(bad), std::invalid_argument) << bad;
}

}  // namespace
}  // namespace lw::viewer
