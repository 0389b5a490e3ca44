#include "pipeline/store_verify.h"

#include <gtest/gtest.h>

#include <random>

#include "io/image_io.h"
#include "pipeline/store_build.h"
#include "tests/io/io_test_util.h"

namespace lw {
namespace {

// Rows of an image held in memory, for check_slice.
class ImageRows : public RowReader {
 public:
  explicit ImageRows(const Image& img) : img_(img) {}
  void next(float* planes) override {
    for (int c = 0; c < img_.channels(); ++c)
      std::copy_n(img_.plane(c) + static_cast<size_t>(y_) * img_.width, img_.width, planes + static_cast<size_t>(c) * img_.width);
    ++y_;
  }

 private:
  const Image& img_;
  int y_ = 0;
};

// Every layout by bands: a lossless build compares equal to its input,
// and an input that differs in one pixel is caught at that pixel, with
// both values (integer data stops there).
TEST(StoreVerify, EveryLayoutComparesByBandsAndFindsTheDifferingPixel) {
  const std::string dir = test::temp_dir("store_verify");
  std::mt19937 rng(7);
  for (Layout layout : {Layout::kBalanced, Layout::kStandard, Layout::kNonstandard}) {
    for (int trial = 0; trial < 2; ++trial) {
      // Over 4096 wide: bands of at most 128 rows (2 MiB), several of them.
      const int w = 4096 + static_cast<int>(rng() % 300), h = 160 + static_cast<int>(rng() % 120);
      const bool rgb = rng() % 2;
      const Image img = test::noise_image(w, h, rgb ? std::vector<std::string>{"R", "G", "B"} : std::vector<std::string>{"Y"},
                                          PixelType::kUInt8, rng());
      const std::string in = dir + "/in.png";
      write_image(in, img, PixelType::kUInt8);
      StoreBuildOptions o;
      o.build.layout = layout;
      o.build.levels = 1 + static_cast<int>(rng() % 3);
      o.build.tile_size = 16;
      o.codec = layout == Layout::kBalanced ? StoreCodec::kCompact : StoreCodec::kExr;
      const std::string out = dir + (layout == Layout::kBalanced ? "/s.lws" : "/s.exr");
      build_store(*open_slices({in}), out, o);
      const auto store = open_store(out);
      const std::string what = std::string(layout_name(layout)) + " " + std::to_string(w) + "x" + std::to_string(h);
      {
        ImageRows rows(img);
        const SliceCheck k = check_slice(*store, 0, rows, PixelType::kUInt8, true);
        EXPECT_EQ(k.worst, 0) << what;
        EXPECT_EQ(k.x, -1) << what;
      }
      Image changed = img;
      // Below the first band.
      const int x = static_cast<int>(rng() % w), y = 128 + static_cast<int>(rng() % (h - 128));
      const int c = static_cast<int>(rng() % img.channels());
      float& v = changed.plane(c)[static_cast<size_t>(y) * w + x];
      const float was = v;
      v = was < 128 ? was + 7 : was - 7;
      ImageRows rows(changed);
      const SliceCheck k = check_slice(*store, 0, rows, PixelType::kUInt8, true);
      EXPECT_TRUE(k.stopped) << what;
      EXPECT_EQ(k.x, x) << what;
      EXPECT_EQ(k.y, y) << what;
      EXPECT_EQ(k.channel, c) << what;
      EXPECT_EQ(k.got, was) << what;
      EXPECT_EQ(k.want, v) << what;
      EXPECT_EQ(k.worst, 7) << what;
    }
  }
}

}  // namespace
}  // namespace lw
