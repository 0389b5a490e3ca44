#include "pipeline/reconstruct_bands.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <random>

#include "common/io_error.h"
#include "io/slice_source.h"
#include "pipeline/reconstruct.h"
#include "pipeline/store_build.h"
#include "tests/io/io_test_util.h"
#include "tests/pipeline/random_roi.h"
#include "wavelet/filter_set.h"

namespace lw {
namespace {

// The bands of `level`, stacked, next to the whole-image path's result:
// the same size, and every sample the same float, bit for bit.
void expect_bands_equal_whole(const StoreReader& store, int part, int level, int band_rows, const std::string& what) {
  const Image whole = reconstruct_level(store, part, level);
  const LevelExtent size = reconstructed_extent(store.header(part), level);
  ASSERT_EQ(whole.width, size.width) << what;
  ASSERT_EQ(whole.height, size.height) << what;
  int next = 0;
  reconstruct_level_bands(store, part, level, band_rows, [&](int y0, const Image& band) {
    ASSERT_EQ(y0, next) << what;
    ASSERT_EQ(band.width, whole.width) << what;
    ASSERT_GT(band.height, 0) << what;
    ASSERT_EQ(band.channel_names, whole.channel_names) << what;
    ASSERT_EQ(band.pixel_type, whole.pixel_type) << what;
    for (int c = 0; c < band.channels(); ++c)
      for (int y = 0; y < band.height; ++y)
        ASSERT_EQ(0, std::memcmp(band.plane(c) + static_cast<size_t>(y) * band.width,
                                 whole.plane(c) + static_cast<size_t>(y0 + y) * whole.width, sizeof(float) * band.width))
            << what << ": channel " << c << " row " << y0 + y;
    next = y0 + band.height;
  });
  EXPECT_EQ(next, whole.height) << what;
}

// Random sizes, depths, filter sets, integer and float transforms, both
// store formats, gray volumes and RGB images of 8/16-bit and float samples,
// random band heights (one row up to more than the image): the bands are
// the whole level, bit for bit, at every level.
TEST(ReconstructBands, StackedBandsEqualTheWholeLevel) {
  const std::string dir = test::temp_dir("bands");
  std::mt19937 rng(20);
  const std::vector<FilterSet>& sets = filter_sets();
  const PixelType types[] = {PixelType::kUInt8, PixelType::kUInt16, PixelType::kFloat};
  int built = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const PixelType t = types[trial % 3];
    const bool rgb = rng() % 2;
    const bool lws = rng() % 3 != 0;
    const bool integer = lws && is_integer(t) && rng() % 2;
    const int w = 20 + static_cast<int>(rng() % 140), h = 20 + static_cast<int>(rng() % 140);
    const int depth = rgb ? 1 : 1 + static_cast<int>(rng() % 3);
    std::vector<std::string> inputs;
    for (int z = 0; z < depth; ++z) {
      const std::string in = dir + "/in" + std::to_string(trial) + "_" + std::to_string(z) + ".tif";
      write_image(in, test::noise_image(w, h, rgb ? std::vector<std::string>{"R", "G", "B"} : std::vector<std::string>{"Y"},
                                        t, rng()),
                  t);
      inputs.push_back(in);
    }
    StoreBuildOptions o;
    o.build.filter = sets[rng() % sets.size()].name;
    o.build.levels = 1 + static_cast<int>(rng() % 3);
    o.build.tile_size = 16 << (rng() % 3);
    o.codec = lws ? StoreCodec::kCompact : StoreCodec::kExr;
    o.transform = integer ? TransformKind::kInteger : TransformKind::kFloat;
    if (!integer) o.color = ColorTransform::kNone;
    const std::string out = dir + "/s" + std::to_string(trial) + (lws ? ".lws" : ".exr");
    const std::string what = "trial " + std::to_string(trial) + " " + o.build.filter + " " + std::to_string(w) + "x" +
                             std::to_string(h) + "x" + std::to_string(depth) + (rgb ? " rgb " : " gray ") +
                             pixel_type_name(t) + (integer ? " integer" : " float") + (lws ? " lws" : " exr");
    try {
      build_store(*open_slices(inputs), out, o);
    } catch (const IoError& e) {  // a depth this size or type cannot take
      continue;
    }
    ++built;
    const auto store = open_store(out);
    for (int p = 0; p < store->parts(); ++p)
      for (int level = 0; level <= store->header(p).levels; ++level) {
        const int rows = 1 + static_cast<int>(rng() % 70);
        expect_bands_equal_whole(*store, p, level, rows, what + " part " + std::to_string(p) + " level " +
                                                             std::to_string(level) + " bands of " + std::to_string(rows));
        if (HasFatalFailure()) return;
      }
  }
  EXPECT_GE(built, 20);
}

// The standard and nonstandard layouts and --fit resample builds (any
// layout) by bands too: random sizes, depths, filter sets, both store
// formats (float transforms: the integer one is balanced and padded only),
// gray volumes and RGB images of 8/16-bit and float samples, random band
// heights: the bands are the whole path's level (the whole transform read,
// reconstructed and, at a resampled level 0, resized), bit for bit.
TEST(ReconstructBands, OtherLayoutsAndResampledBuildsToo) {
  const std::string dir = test::temp_dir("bands_other");
  std::mt19937 rng(21);
  const std::vector<FilterSet>& sets = filter_sets();
  const PixelType types[] = {PixelType::kUInt8, PixelType::kUInt16, PixelType::kFloat};
  const Layout layouts[] = {Layout::kStandard, Layout::kNonstandard, Layout::kBalanced};
  int built = 0, resampled = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const PixelType t = types[rng() % 3];
    const bool rgb = rng() % 2;
    const bool lws = rng() % 2;
    const Layout layout = layouts[trial % 3];
    // Every balanced trial is resampled (its padded builds are the test above).
    const Fit fit = layout == Layout::kBalanced || rng() % 3 == 0 ? Fit::kResample : Fit::kPad;
    const int w = 20 + static_cast<int>(rng() % 140), h = 20 + static_cast<int>(rng() % 140);
    const int depth = rgb ? 1 : 1 + static_cast<int>(rng() % 2);
    std::vector<std::string> inputs;
    for (int z = 0; z < depth; ++z) {
      // PNG: with a .tif written by libtiff and read by OpenImageIO, one
      // process crashed in LeakSanitizer's own tracer at exit (after the
      // test passed; no ASan report); float samples need a .tif or .exr.
      const std::string in = dir + "/in" + std::to_string(trial) + "_" + std::to_string(z) +
                             (t == PixelType::kFloat ? ".exr" : ".png");
      write_image(in, test::noise_image(w, h, rgb ? std::vector<std::string>{"R", "G", "B"} : std::vector<std::string>{"Y"},
                                        t, rng()),
                  t);
      inputs.push_back(in);
    }
    StoreBuildOptions o;
    o.build.filter = sets[rng() % sets.size()].name;
    o.build.levels = 1 + static_cast<int>(rng() % 3);
    o.build.tile_size = 16 << (rng() % 3);
    o.build.layout = layout;
    o.build.fit = fit;
    o.codec = lws ? StoreCodec::kCompact : StoreCodec::kExr;
    o.transform = TransformKind::kFloat;
    o.color = ColorTransform::kNone;
    const std::string out = dir + "/s" + std::to_string(trial) + (lws ? ".lws" : ".exr");
    const std::string what = "trial " + std::to_string(trial) + " " + layout_name(layout) + " " + fit_name(fit) + " " +
                             o.build.filter + " " + std::to_string(w) + "x" + std::to_string(h) + "x" +
                             std::to_string(depth) + (rgb ? " rgb " : " gray ") + pixel_type_name(t) +
                             (lws ? " lws" : " exr") + " tiles " + std::to_string(o.build.tile_size);
    try {
      build_store(*open_slices(inputs), out, o);
    } catch (const IoError& e) {  // levels this size or type cannot take
      continue;
    }
    ++built;
    resampled += fit == Fit::kResample;
    const auto store = open_store(out);
    for (int p = 0; p < store->parts(); ++p)
      for (int level = 0; level <= store->header(p).levels; ++level) {
        const int rows = 1 + static_cast<int>(rng() % 70);
        expect_bands_equal_whole(*store, p, level, rows, what + " part " + std::to_string(p) + " level " +
                                                             std::to_string(level) + " bands of " + std::to_string(rows));
        if (HasFatalFailure()) return;
      }
  }
  EXPECT_GE(built, 24);
  EXPECT_GE(resampled, 12);
}

TEST(ReconstructBands, BandRowsFollowTheBudget) {
  PartHeader h;
  h.original_width = 32768;
  h.original_height = 32768;
  h.padded_width = h.padded_height = 32768;
  h.channels = {"Y"};
  h.tile_size = 64;
  // 2 MiB of float rows, a multiple of the tile size: 64 rows of 8192.
  EXPECT_EQ(default_band_rows(h, 0), 64);
  EXPECT_EQ(default_band_rows(h, 2), 64);
  EXPECT_EQ(default_band_rows(h, 4), 256);
  h.channels = {"R", "G", "B"};
  EXPECT_EQ(default_band_rows(h, 0), 64);  // never less than a tile row
  EXPECT_LT(band_cache_bytes(h, 0, 64), size_t{256} << 20);
}

// With band_cache_bytes, the bands decode each tile about once: no more
// tiles than the whole level read through an unbounded cache.
TEST(ReconstructBands, TheBoundedCacheDecodesEachTileOnce) {
  const std::string dir = test::temp_dir("bands_cache");
  const std::string in = dir + "/in.tif";
  write_image(in, test::noise_image(900, 600, {"R", "G", "B"}, PixelType::kUInt8, 4), PixelType::kUInt8);
  StoreBuildOptions o;
  build_store(*open_slices({in}), dir + "/s.lws", o);
  const auto whole = open_store(dir + "/s.lws", size_t{1} << 30);
  reconstruct_level(*whole, 0, 0);
  const PartHeader& h = whole->header(0);
  const int rows = default_band_rows(h, 0, 1u << 20);
  ASSERT_LT(rows, 200);  // several bands
  const auto banded = open_store(dir + "/s.lws", band_cache_bytes(h, 0, rows));
  reconstruct_level_bands(*banded, 0, 0, rows, [](int, const Image&) {});
  EXPECT_LE(banded->tiles_read(), whole->tiles_read() * 11 / 10) << "whole level: " << whole->tiles_read();
}

// The same for the other layouts: the standard layout's bands hold a tile
// row of every coarser level's details in the cache, the nonstandard's a
// footprint like the balanced one's.
TEST(ReconstructBands, TheBoundedCacheDecodesEachTileOnceInEveryLayout) {
  const std::string dir = test::temp_dir("bands_cache_layouts");
  const std::string in = dir + "/in.png";
  // 8192 x 512 in tiles of 32: the transform (16 MiB of floats) several
  // times the smallest cache (4 MiB, 128 of its rows), a standard-layout
  // band's footprint more than that.
  write_image(in, test::noise_image(8192, 512, {"Y"}, PixelType::kUInt8, 4), PixelType::kUInt8);
  for (Layout layout : {Layout::kStandard, Layout::kNonstandard}) {
    SCOPED_TRACE(layout_name(layout));
    StoreBuildOptions o;
    o.build.layout = layout;
    o.build.levels = 4;
    o.build.tile_size = 32;
    o.codec = StoreCodec::kExr;
    const std::string out = dir + "/s_" + layout_name(layout) + ".exr";
    build_store(*open_slices({in}), out, o);
    const auto whole = open_store(out, size_t{1} << 30);
    const PartHeader& h = whole->header(0);
    for (int level : {0, 1}) {
      whole->clear_cache();
      whole->reset_tiles_read();
      reconstruct_level_bands(*whole, 0, level, 0, [](int, const Image&) {});  // every tile once, all kept
      const int rows = default_band_rows(h, level, 64u << 10);
      ASSERT_LE(rows * 8, h.padded_height >> level);  // several bands
      const auto banded = open_store(out, band_cache_bytes(h, level, rows));
      reconstruct_level_bands(*banded, 0, level, rows, [](int, const Image&) {});
      EXPECT_LE(banded->tiles_read(), whole->tiles_read() * 11 / 10)
          << "level " << level << ", whole level: " << whole->tiles_read() << " (cache " << banded->cache().byte_budget()
          << " bytes, bands of " << rows << ")";
    }
  }
}

// Query windows by bands of rows: the whole window, bit for bit, for
// random windows, depths and band heights, integer and float transforms.
TEST(ReconstructBands, RoiBandsEqualTheWholeWindow) {
  const std::string dir = test::temp_dir("bands_roi");
  std::mt19937 rng(3);
  for (int trial = 0; trial < 4; ++trial) {
    const std::string in = dir + "/in" + std::to_string(trial) + ".tif";
    const PixelType t = trial % 2 ? PixelType::kUInt16 : PixelType::kFloat;
    write_image(in, test::noise_image(120, 100, {"R", "G", "B"}, t, rng()), t);
    StoreBuildOptions o;
    o.build.levels = 3;
    o.build.filter = filter_sets()[rng() % filter_sets().size()].name;
    build_store(*open_slices({in}), dir + "/s" + std::to_string(trial) + ".lws", o);
    const auto store = open_store(dir + "/s" + std::to_string(trial) + ".lws");
    const PartHeader& h = store->header(0);
    for (int q = 0; q < 4; ++q) {
      const RoiRequest req = test::random_roi(h, 4, rng);
      const Image whole = reconstruct_roi(*store, 0, req);
      const int rows = 1 + static_cast<int>(rng() % 9);
      int next = 0;
      reconstruct_roi_bands(*store, 0, req, rows, [&](int y0, const Image& band) {
        ASSERT_EQ(y0, next);
        ASSERT_EQ(band.width, whole.width);
        for (int c = 0; c < 3; ++c)
          ASSERT_EQ(0, std::memcmp(band.plane(c), whole.plane(c) + static_cast<size_t>(y0) * whole.width,
                                   sizeof(float) * band.width * band.height))
              << "trial " << trial << " request " << q << " channel " << c << " band at " << y0;
        next = y0 + band.height;
      });
      EXPECT_EQ(next, whole.height);
    }
  }
}

TEST(ReconstructBands, LevelOutsideTheStoreIsAnError) {
  const std::string dir = test::temp_dir("bands_err");
  const std::string in = dir + "/in.tif";
  write_image(in, test::noise_image(40, 40, {"Y"}, PixelType::kUInt8, 4), PixelType::kUInt8);
  StoreBuildOptions o;
  o.build.levels = 2;
  build_store(*open_slices({in}), dir + "/s.lws", o);
  const auto store = open_store(dir + "/s.lws");
  EXPECT_THROW(reconstruct_level_bands(*store, 0, 3, 0, [](int, const Image&) {}), IoError);
}

}  // namespace
}  // namespace lw
