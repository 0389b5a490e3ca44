// roi --keep by bands against the whole window: the streamed thresholds are
// window_threshold's, and the bands, stacked, are reconstruct_roi(..., keep)
// bit for bit, over random windows, depths, fractions, band heights and
// collect limits, integer and float transforms, gray and RGB.
#include "pipeline/roi_keep_bands.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "io/slice_source.h"
#include "pipeline/reconstruct.h"
#include "pipeline/store_build.h"
#include "tests/io/io_test_util.h"
#include "tests/pipeline/random_roi.h"
#include "wavelet/filter_set.h"

namespace lw {
namespace {

TEST(RoiKeepBands, StackedBandsEqualTheWholeThresholdedWindow) {
  const std::string dir = test::temp_dir("roi_keep_bands");
  std::mt19937 rng(11);
  for (int trial = 0; trial < 8; ++trial) {
    const PixelType t = trial % 3 == 0 ? PixelType::kFloat : trial % 3 == 1 ? PixelType::kUInt8 : PixelType::kUInt16;
    const bool rgb = trial % 2;
    const std::string in = dir + "/in" + std::to_string(trial) + ".tif";
    Image img = test::noise_image(40 + static_cast<int>(rng() % 100), 40 + static_cast<int>(rng() % 100),
                                  rgb ? std::vector<std::string>{"R", "G", "B"} : std::vector<std::string>{"Y"}, t, rng());
    for (size_t i = 0; i < img.planes.size(); i += 3) img.planes[i] = 0;  // ties (and zero coarse samples)
    write_image(in, img, t);
    StoreBuildOptions o;
    o.build.levels = 1 + static_cast<int>(rng() % 3);
    o.build.filter = filter_sets()[rng() % filter_sets().size()].name;
    o.build.tile_size = 16 << (rng() % 2);
    if (t == PixelType::kFloat) o.color = ColorTransform::kNone;
    const std::string store_path = dir + "/s" + std::to_string(trial) + ".lws";
    build_store(*open_slices({in}), store_path, o);
    const auto store = open_store(store_path);
    const PartHeader& h = store->header(0);
    for (int q = 0; q < 4; ++q) {
      const RoiRequest req = test::random_roi(h, h.levels + 1, rng);
      const double keep = q == 0 ? 0.5 : std::uniform_real_distribution<double>(0.001, 0.999)(rng);
      const size_t limits[] = {1, 100, 0};
      const size_t limit = limits[rng() % 3];
      const int rows = 1 + static_cast<int>(rng() % 9);
      const std::string what = "trial " + std::to_string(trial) + " request " + std::to_string(q) + " keep " +
                               std::to_string(keep) + " rows " + std::to_string(rows) + " limit " + std::to_string(limit);
      const Image whole = reconstruct_roi(*store, 0, req, keep);
      int next = 0;
      reconstruct_roi_keep_bands(*store, 0, req, keep, rows, [&](int y0, const Image& band) {
        ASSERT_EQ(y0, next) << what;
        ASSERT_EQ(band.width, whole.width) << what;
        ASSERT_EQ(band.pixel_type, PixelType::kFloat) << what;
        for (int c = 0; c < band.channels(); ++c)
          ASSERT_EQ(0, std::memcmp(band.plane(c), whole.plane(c) + static_cast<size_t>(y0) * whole.width,
                                   sizeof(float) * band.width * band.height))
              << what << " channel " << c << " band at " << y0;
        next = y0 + band.height;
      }, limit);
      EXPECT_EQ(next, whole.height) << what;
      if (HasFatalFailure()) return;
    }
  }
}

TEST(RoiKeepBands, AFractionOutsideZeroToOneIsAnError) {
  const std::string dir = test::temp_dir("roi_keep_err");
  write_image(dir + "/in.tif", test::noise_image(40, 40, {"Y"}, PixelType::kUInt8, 4), PixelType::kUInt8);
  StoreBuildOptions o;
  o.build.levels = 2;
  build_store(*open_slices({dir + "/in.tif"}), dir + "/s.lws", o);
  const auto store = open_store(dir + "/s.lws");
  const RoiRequest req{2, 0, 0, 8, 8, 1};
  EXPECT_ANY_THROW(reconstruct_roi_keep_bands(*store, 0, req, 0, 4, [](int, const Image&) {}));
  EXPECT_ANY_THROW(roi_keep_thresholds(*store, 0, req, 1.5));
}

}  // namespace
}  // namespace lw
