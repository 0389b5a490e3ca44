#include "pipeline/reconstruct.h"
#include "pipeline/transform_build.h"

#include <gtest/gtest.h>

#include <random>

#include "common/io_error.h"

namespace lw {
namespace {

Image random_image(int w, int h, int channels, PixelType t, unsigned seed) {
  std::mt19937 rng(seed);
  Image img;
  img.width = w;
  img.height = h;
  img.pixel_type = t;
  const char* names[] = {"R", "G", "B", "A"};
  for (int c = 0; c < channels; ++c) img.channel_names.push_back(channels == 1 ? "Y" : names[c]);
  img.planes.resize(static_cast<size_t>(w) * h * channels);
  const unsigned top = static_cast<unsigned>(pixel_type_max(t));
  for (float& v : img.planes) v = static_cast<float>(rng() % (top + 1));
  return img;
}

// Any size: lossless padding and crop give back every pixel of 8/16-bit
// images, for every filter set, at the default depth.
TEST(TransformJobs, IntegerImagesOfAnySizeComeBackExactly) {
  std::mt19937 rng(2);
  for (const FilterSet& f : filter_sets()) {
    const PixelType t = (rng() & 1) ? PixelType::kUInt8 : PixelType::kUInt16;
    const Image img = random_image(33 + static_cast<int>(rng() % 60), 17 + static_cast<int>(rng() % 60),
                                   1 + static_cast<int>(rng() % 3), t, rng());
    BuildOptions o;
    o.filter = f.name;
    const TransformData tr = build_transform(img, o, "mem");
    EXPECT_GE(tr.header.levels, 1) << f.name;
    const Image back = reconstruct_level(tr, 0, 1, "mem");
    ASSERT_EQ(back.width, img.width);
    ASSERT_EQ(back.height, img.height);
    for (size_t i = 0; i < img.planes.size(); ++i)
      ASSERT_EQ(std::nearbyint(back.planes[i]), img.planes[i]) << f.name << " at " << i;
  }
}

TEST(TransformJobs, LevelsCropToTheOriginalFootprint) {
  const Image img = random_image(100, 61, 1, PixelType::kUInt8, 5);
  BuildOptions o;
  o.levels = 3;
  const TransformData tr = build_transform(img, o, "mem");
  EXPECT_EQ(tr.header.padded_width, 104);
  EXPECT_EQ(tr.header.padded_height, 64);
  const Image l2 = reconstruct_level(tr, 2, 1, "mem");
  EXPECT_EQ(l2.width, 25);
  EXPECT_EQ(l2.height, 16);
  const Image l3 = reconstruct_level(tr, 3, 1, "mem");
  EXPECT_EQ(l3.width, 13);
  EXPECT_EQ(l3.height, 8);
}

TEST(TransformJobs, RoiMatchesTheLevelImage) {
  const Image img = random_image(256, 192, 3, PixelType::kUInt8, 9);
  BuildOptions o;
  o.levels = 4;
  const TransformData tr = build_transform(img, o, "mem");
  const RoiRequest req{3, 4, 2, 8, 8, 2};  // level 3 -> level 1
  const Image roi = reconstruct_roi(tr, req, "mem");
  const Image l1 = reconstruct_level(tr, 1, 1, "mem");
  ASSERT_EQ(roi.width, 32);
  for (int c = 0; c < 3; ++c)
    for (int y = 0; y < 32; ++y)
      for (int x = 0; x < 32; ++x)
        ASSERT_EQ(roi.plane(c)[y * 32 + x], l1.plane(c)[(y + 8) * l1.width + x + 16]);
}

TEST(TransformJobs, ClearErrors) {
  const Image img = random_image(64, 64, 1, PixelType::kUInt16, 1);
  BuildOptions o;
  o.levels = 9;
  EXPECT_THROW(build_transform(img, o, "x.png"), IoError);  // 2^9 > 64
  o.levels = 4;
  o.filter = "nope";
  EXPECT_THROW(build_transform(img, o, "x.png"), IoError);
  o.filter = "short-cubic";  // 16-bit exact only to 2 levels
  try {
    build_transform(img, o, "x.png");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("exact"), std::string::npos) << e.what();
  }
  Image nan = random_image(16, 16, 1, PixelType::kFloat, 1);
  nan.planes[5] = std::nanf("");
  EXPECT_THROW(build_transform(nan, BuildOptions{}, "n.exr"), IoError);
}

TEST(TransformJobs, ResampleFitUsesPowerOfTwoMultiples) {
  const Image img = random_image(99, 70, 1, PixelType::kUInt8, 3);
  BuildOptions o;
  o.levels = 3;
  o.fit = Fit::kResample;
  const TransformData tr = build_transform(img, o, "mem");
  EXPECT_EQ(tr.header.padded_width % 8, 0);
  EXPECT_EQ(tr.header.padded_width, 96);  // round(99/8) = 12
  EXPECT_EQ(tr.header.padded_height, 72);  // round(70/8) = 9
  const Image back = reconstruct_level(tr, 0, 1, "mem");
  EXPECT_EQ(back.width, 99);
  EXPECT_EQ(back.height, 70);
}

}  // namespace
}  // namespace lw
