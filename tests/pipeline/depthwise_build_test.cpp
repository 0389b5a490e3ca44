#include "pipeline/depthwise_build.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "common/io_error.h"
#include "pipeline/reconstruct.h"
#include "pipeline/store_compress.h"
#include "pipeline/store_merge.h"
#include "store/store.h"
#include "tests/io/io_test_util.h"

namespace lw {
namespace {

// Slices that share a smooth base (so that the z transform has something
// to take) plus noise of their own.
std::string make_stack(const std::string& dir, int slices, int w, int h, PixelType t, int channels, unsigned seed) {
  std::filesystem::create_directories(dir);
  const std::vector<std::string> ch = channels == 1 ? std::vector<std::string>{"Y"} : std::vector<std::string>{"R", "G", "B"};
  const Image base = test::noise_image(w, h, ch, t, seed);
  for (int z = 0; z < slices; ++z) {
    Image img = test::noise_image(w, h, ch, t, seed + 1 + z);
    const float top = t == PixelType::kUInt8 ? 255.f : 65535.f;
    for (size_t i = 0; i < img.planes.size(); ++i)
      img.planes[i] = std::fmod(base.planes[i] + std::floor(img.planes[i] / 16), top + 1);
    write_image(dir + "/s" + std::to_string(z) + ".png", img, t);
  }
  return dir;
}

// Every coefficient of every slice, as the store hands them out.
std::vector<int32_t> slice_coefficients(const StoreReader& s, int part) {
  const PartHeader& h = s.header(part);
  std::vector<int32_t> out;
  for (int c = 0; c < static_cast<int>(h.channels.size()); ++c) {
    std::vector<int32_t> v(static_cast<size_t>(h.padded_width) * h.padded_height);
    s.read(part, c, {0, 0, h.padded_width, h.padded_height}, v.data(), h.padded_width);
    out.insert(out.end(), v.begin(), v.end());
  }
  return out;
}

// Over random stacks (depths, sizes, 8/16-bit, gray and RGB, filters along
// z and in 2D, tile sizes): a depthwise store hands out exactly the
// per-slice store's coefficients for every slice, read in any order from a
// cold cache, and every slice reconstructs to its input bit for bit.
TEST(DepthwiseBuild, SlicesAreThePerSliceStoresAndExact) {
  std::mt19937 rng(2121);
  const char* zfilters[] = {"haar", "bior2.2", "linear", "d4", "short-quadratic"};
  for (int t = 0; t < 16; ++t) {
    const std::string dir = test::temp_dir("depthwise" + std::to_string(t));
    const int slices = 1 + static_cast<int>(rng() % 19), w = 20 + static_cast<int>(rng() % 90),
              h = 20 + static_cast<int>(rng() % 70);
    const PixelType type = rng() % 2 ? PixelType::kUInt16 : PixelType::kUInt8;
    const int channels = rng() % 3 == 0 ? 3 : 1;
    const std::string stack = make_stack(dir + "/stack", slices, w, h, type, channels, 50 + t);
    const auto src = open_slices({stack});
    StoreBuildOptions o;
    o.build.levels = 1 + static_cast<int>(rng() % 2);
    o.build.tile_size = rng() % 2 ? 16 : 32;
    if (rng() % 2) o.build.filter = "haar";
    build_store(*src, dir + "/plain.lws", o);
    o.depthwise_levels = 1 + static_cast<int>(rng() % 3);
    o.depthwise_filter = zfilters[rng() % 5];
    o.depthwise_context = static_cast<int>(rng() % (o.build.levels + 1));  // partial tiles too: 16/32 vs odd sizes
    const std::string what = std::to_string(slices) + " slices " + std::to_string(w) + "x" + std::to_string(h) +
                             " L=" + std::to_string(o.depthwise_levels) + " " + o.depthwise_filter +
                             " context " + std::to_string(o.depthwise_context);
    try {
      build_store(*src, dir + "/z.lws", o);
    } catch (const IoError& e) {  // a stack too short for the first group: refused, nothing written
      EXPECT_NE(std::string(e.what()).find("take no depthwise level"), std::string::npos) << what << ": " << e.what();
      EXPECT_FALSE(std::filesystem::exists(dir + "/z.lws"));
      continue;
    }
    const auto plain = open_store(dir + "/plain.lws");
    const auto z = open_store(dir + "/z.lws");
    ASSERT_EQ(z->parts(), slices);
    EXPECT_EQ(z->header(0).format_version, kDepthwiseStoreFormatVersion) << what;
    EXPECT_EQ(z->header(0).depthwise_levels, o.depthwise_levels);
    EXPECT_EQ(plain->header(0).format_version, 3);
    std::vector<int> order(slices);
    for (int i = 0; i < slices; ++i) order[i] = i;
    std::shuffle(order.begin(), order.end(), rng);
    for (int p : order) {
      z->clear_cache();
      ASSERT_EQ(slice_coefficients(*z, p), slice_coefficients(*plain, p)) << what << " slice " << p;
      EXPECT_EQ(z->header(p).value_min, plain->header(p).value_min);
      EXPECT_EQ(z->header(p).value_max, plain->header(p).value_max);
    }
    const auto fresh = open_store(dir + "/z.lws");
    for (int p = 0; p < slices; ++p) {
      const Image want = read_image(stack + "/s" + std::to_string(p) + ".png");
      const Image got = reconstruct_level(*fresh, p, 0);
      ASSERT_EQ(got.planes, want.planes) << what << " slice " << p;
    }
  }
}

// A cold read of one slice of a haar store decodes L + 1 parts' tiles, and
// the slices it makes on the way come from the cache.
TEST(DepthwiseBuild, HaarSliceReadDecodesOnePartALevelPlusOne) {
  const std::string dir = test::temp_dir("depthwise_cost");
  const std::string stack = make_stack(dir + "/stack", 8, 64, 64, PixelType::kUInt16, 1, 7);
  const auto src = open_slices({stack});
  StoreBuildOptions o;
  o.build.tile_size = 32;  // 4 tiles a slice
  o.depthwise_levels = 3;
  build_store(*src, dir + "/z.lws", o);
  const auto z = open_store(dir + "/z.lws");
  slice_coefficients(*z, 5);
  EXPECT_EQ(z->tiles_read(), 4 * 4);  // parts 0, 1, 3, 6
  z->reset_tiles_read();
  slice_coefficients(*z, 4);  // the same cone: already delivered
  EXPECT_EQ(z->tiles_read(), 0);
}

// Refused before anything is written: a slice range, float data, an
// OpenEXR store, an unknown filter along z; merge refuses its parts;
// compress makes an ordinary (format 3) store of the same slices.
TEST(DepthwiseBuild, RefusalsAndTheOtherCommands) {
  const std::string dir = test::temp_dir("depthwise_refuse");
  const std::string stack = make_stack(dir + "/stack", 4, 32, 32, PixelType::kUInt8, 1, 3);
  const auto src = open_slices({stack});
  StoreBuildOptions o;
  o.depthwise_levels = 2;
  StoreBuildOptions r = o;
  r.last_slice = 1;
  EXPECT_THROW(build_store(*src, dir + "/a.lws", r), IoError);
  r = o;
  r.transform = TransformKind::kFloat;
  EXPECT_THROW(build_store(*src, dir + "/a.lws", r), IoError);
  EXPECT_THROW(build_store(*src, dir + "/a.exr", o), IoError);
  r = o;
  r.depthwise_filter = "nonesuch";
  EXPECT_THROW(build_store(*src, dir + "/a.lws", r), IoError);
  EXPECT_FALSE(std::filesystem::exists(dir + "/a.lws"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/a.exr"));

  build_store(*src, dir + "/z.lws", o);
  try {
    merge_stores({dir + "/z.lws"}, dir + "/m.lws");
    ADD_FAILURE() << "merged a depthwise store";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("depthwise"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/m.lws"));
  CompressOptions c;
  c.keep = 1;
  compress_store(dir + "/z.lws", dir + "/c.lws", c);
  const auto z = open_store(dir + "/z.lws");
  const auto cs = open_store(dir + "/c.lws");
  EXPECT_EQ(cs->header(0).format_version, 3);
  EXPECT_EQ(cs->header(0).depthwise_levels, 0);
  for (int p = 0; p < 4; ++p) EXPECT_EQ(slice_coefficients(*cs, p), slice_coefficients(*z, p)) << p;
}

}  // namespace
}  // namespace lw
