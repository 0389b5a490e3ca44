// compress --keep and --l2-error streaming (strips, radix passes, band
// reconstructions) against the whole-slice path they replace: the same
// file, byte for byte, and the same statistics,
// over random sizes, depths, filter sets, transforms, formats, fractions and
// strip heights, on images with many ties at the threshold.
#include "pipeline/store_compress.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <random>

#include "common/io_error.h"
#include "io/slice_source.h"
#include "pipeline/store_build.h"
#include "store/store.h"
#include "tests/io/io_test_util.h"
#include "wavelet/filter_set.h"

namespace lw {
namespace {

std::string bytes_of(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

// Flat blocks of a few values with noise on some: the transform has runs of
// equal details (zeros above all), so thresholds fall inside ties.
Image blocky_image(int w, int h, const std::vector<std::string>& channels, PixelType t, std::mt19937& rng) {
  Image img = test::noise_image(w, h, channels, t, rng());
  const int block = 4 << (rng() % 3);
  const float hi = is_integer(t) ? static_cast<float>(pixel_type_max(t)) : 1.0f;
  for (int c = 0; c < img.channels(); ++c)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const unsigned cell = static_cast<unsigned>((x / block) * 7919 + (y / block) * 104729 + c);
        if (cell % 3 != 0) img.plane(c)[static_cast<size_t>(y) * w + x] = hi * static_cast<float>(cell % 4) / 4;
      }
  return img;
}

TEST(StoreCompress, KeepStreamingWritesWhatTheWholeSlicePathWrites) {
  const std::string dir = test::temp_dir("compress_keep");
  std::mt19937 rng(20);
  const std::vector<FilterSet>& sets = filter_sets();
  const PixelType types[] = {PixelType::kUInt8, PixelType::kUInt16, PixelType::kFloat};
  int compared = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const PixelType t = types[trial % 3];
    const bool rgb = rng() % 2;
    const bool lws = rng() % 3 != 0;
    const bool integer = lws && is_integer(t) && rng() % 3 != 0;
    const int w = 9 + static_cast<int>(rng() % 150), h = 9 + static_cast<int>(rng() % 150);
    const int depth = rgb ? 1 : 1 + static_cast<int>(rng() % 2);
    std::vector<std::string> inputs;
    for (int z = 0; z < depth; ++z) {
      const std::string in = dir + "/in" + std::to_string(trial) + "_" + std::to_string(z) + ".tif";
      write_image(in, blocky_image(w, h, rgb ? std::vector<std::string>{"R", "G", "B"} : std::vector<std::string>{"Y"}, t, rng), t);
      inputs.push_back(in);
    }
    StoreBuildOptions b;
    b.build.filter = sets[rng() % sets.size()].name;
    b.build.levels = 1 + static_cast<int>(rng() % 3);
    b.build.tile_size = 16 << (rng() % 3);
    b.codec = lws ? StoreCodec::kCompact : StoreCodec::kExr;
    b.transform = integer ? TransformKind::kInteger : TransformKind::kFloat;
    if (!integer) b.color = ColorTransform::kNone;
    const std::string ext = lws ? ".lws" : ".exr";
    const std::string store = dir + "/s" + std::to_string(trial) + ext;
    try {
      build_store(*open_slices(inputs), store, b);
    } catch (const IoError&) {  // a depth this size or type cannot take
      continue;
    }
    const double fractions[] = {1.0, 0.5, 0.9, 0.01, 1e-9};
    CompressOptions o;
    o.keep = trial % 5 ? std::uniform_real_distribution<double>(0.001, 1)(rng) : fractions[trial / 5 % 5];
    o.band_rows = 1 + static_cast<int>(rng() % 40);
    const size_t limits[] = {1, 64, 0};
    o.collect_limit = limits[rng() % 3];
    const std::string what = "trial " + std::to_string(trial) + " " + b.build.filter + " " + std::to_string(w) + "x" +
                             std::to_string(h) + "x" + std::to_string(depth) + (rgb ? " rgb " : " gray ") +
                             pixel_type_name(t) + (integer ? " integer" : " float") + ext + " keep " +
                             std::to_string(o.keep) + " rows " + std::to_string(o.band_rows) + " collect " +
                             std::to_string(o.collect_limit);
    const std::string streamed = dir + "/streamed" + std::to_string(trial) + ext;
    const std::string whole = dir + "/whole" + std::to_string(trial) + ext;
    const std::vector<CompressedSlice> a = compress_store(store, streamed, o);
    o.whole_slice = true;
    const std::vector<CompressedSlice> want = compress_store(store, whole, o);
    ASSERT_EQ(a.size(), want.size()) << what;
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].slice, want[i].slice) << what;
      EXPECT_EQ(a[i].kept, want[i].kept) << what;
      EXPECT_EQ(a[i].total, want[i].total) << what;
      EXPECT_NEAR(a[i].relative_l2_error, want[i].relative_l2_error, 1e-6 * want[i].relative_l2_error + 1e-12) << what;
    }
    ASSERT_TRUE(bytes_of(streamed) == bytes_of(whole)) << what;
    ++compared;
  }
  EXPECT_GE(compared, 20);
}

// --l2-error streamed (strips, histogram passes, band reconstructions)
// against the whole-slice search: the same file, byte for byte, the same
// statistics exactly, and the error within the target.
TEST(StoreCompress, L2ErrorStreamingWritesWhatTheWholeSlicePathWrites) {
  const std::string dir = test::temp_dir("compress_l2");
  std::mt19937 rng(21);
  const std::vector<FilterSet>& sets = filter_sets();
  const PixelType types[] = {PixelType::kUInt8, PixelType::kUInt16, PixelType::kFloat};
  int compared = 0, lossy = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const PixelType t = types[trial % 3];
    const bool rgb = rng() % 2;
    const bool lws = rng() % 3 != 0;
    const bool integer = lws && is_integer(t) && rng() % 3 != 0;
    const int w = 9 + static_cast<int>(rng() % 150), h = 9 + static_cast<int>(rng() % 150);
    const int depth = rgb ? 1 : 1 + static_cast<int>(rng() % 2);
    std::vector<std::string> inputs;
    for (int z = 0; z < depth; ++z) {
      const std::string in = dir + "/in" + std::to_string(trial) + "_" + std::to_string(z) + ".tif";
      write_image(in, blocky_image(w, h, rgb ? std::vector<std::string>{"R", "G", "B"} : std::vector<std::string>{"Y"}, t, rng), t);
      inputs.push_back(in);
    }
    StoreBuildOptions b;
    b.build.filter = sets[rng() % sets.size()].name;
    b.build.levels = 1 + static_cast<int>(rng() % 3);
    b.build.tile_size = 16 << (rng() % 3);
    b.codec = lws ? StoreCodec::kCompact : StoreCodec::kExr;
    b.transform = integer ? TransformKind::kInteger : TransformKind::kFloat;
    if (!integer) b.color = ColorTransform::kNone;
    const std::string ext = lws ? ".lws" : ".exr";
    const std::string store = dir + "/s" + std::to_string(trial) + ext;
    try {
      build_store(*open_slices(inputs), store, b);
    } catch (const IoError&) {  // a depth this size or type cannot take
      continue;
    }
    CompressOptions o;
    o.l2_error = std::exp(std::uniform_real_distribution<double>(std::log(1e-4), std::log(0.5))(rng));
    o.band_rows = 1 + static_cast<int>(rng() % 40);
    const std::string what = "trial " + std::to_string(trial) + " " + b.build.filter + " " + std::to_string(w) + "x" +
                             std::to_string(h) + "x" + std::to_string(depth) + (rgb ? " rgb " : " gray ") +
                             pixel_type_name(t) + (integer ? " integer" : " float") + ext + " l2 " +
                             std::to_string(o.l2_error) + " rows " + std::to_string(o.band_rows);
    const std::string streamed = dir + "/streamed" + std::to_string(trial) + ext;
    const std::string whole = dir + "/whole" + std::to_string(trial) + ext;
    const std::vector<CompressedSlice> a = compress_store(store, streamed, o);
    o.whole_slice = true;
    const std::vector<CompressedSlice> want = compress_store(store, whole, o);
    ASSERT_EQ(a.size(), want.size()) << what;
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].slice, want[i].slice) << what;
      EXPECT_EQ(a[i].kept, want[i].kept) << what;
      EXPECT_EQ(a[i].total, want[i].total) << what;
      EXPECT_EQ(a[i].relative_l2_error, want[i].relative_l2_error) << what;
      EXPECT_LE(a[i].relative_l2_error, o.l2_error) << what;
      lossy += a[i].kept < a[i].total;
    }
    ASSERT_TRUE(bytes_of(streamed) == bytes_of(whole)) << what;
    ++compared;
  }
  EXPECT_GE(compared, 20);
  EXPECT_GE(lossy, 10);  // most searches dropped something
}

// The kept coefficients of --l2-error are counted (the nonzero ones in the
// file), and a larger target keeps fewer and errs more, within it.
TEST(StoreCompress, L2ErrorCountsWhatItKeepsAndMeetsItsTarget) {
  const std::string dir = test::temp_dir("compress_l2_count");
  std::mt19937 rng(8);
  write_image(dir + "/in.tif", blocky_image(120, 90, {"Y"}, PixelType::kUInt8, rng), PixelType::kUInt8);
  StoreBuildOptions b;
  b.build.levels = 3;
  build_store(*open_slices({dir + "/in.tif"}), dir + "/s.lws", b);
  CompressOptions o;
  o.band_rows = 8;
  long long last_kept = -1;
  for (double e : {0.2, 0.05, 0.01}) {
    o.l2_error = e;
    const CompressedSlice s = compress_store(dir + "/s.lws", dir + "/k.lws", o).at(0);
    EXPECT_LE(s.relative_l2_error, e) << e;
    EXPECT_GT(s.relative_l2_error, e / 4) << e;
    EXPECT_GT(s.kept, last_kept) << e;
    last_kept = s.kept;
    const auto lossy = open_store(dir + "/k.lws");
    const PartHeader& h = lossy->header(0);
    std::vector<int32_t> v(static_cast<size_t>(h.padded_width) * h.padded_height);
    lossy->read(0, 0, Rect{0, 0, h.padded_width, h.padded_height}, v.data(), h.padded_width);
    long long nonzero = 0;
    for (int32_t c : v) nonzero += c != 0;
    EXPECT_EQ(nonzero, s.kept) << e;
  }
}

// The threshold keeps what the fraction says, ties included: a fraction
// that falls inside a run of equal magnitudes keeps the whole run.
TEST(StoreCompress, KeepCountsTheCoefficientsItKeeps) {
  const std::string dir = test::temp_dir("compress_count");
  std::mt19937 rng(7);
  write_image(dir + "/in.tif", blocky_image(100, 70, {"Y"}, PixelType::kUInt8, rng), PixelType::kUInt8);
  StoreBuildOptions b;
  b.build.levels = 3;
  build_store(*open_slices({dir + "/in.tif"}), dir + "/s.lws", b);
  CompressOptions o;
  o.band_rows = 8;
  double last_error = -1;
  long long last_kept = -1;
  for (double keep : {0.02, 0.1, 0.3, 1.0}) {
    o.keep = keep;
    const CompressedSlice s = compress_store(dir + "/s.lws", dir + "/k.lws", o).at(0);
    EXPECT_GE(s.kept, last_kept) << keep;  // more kept, less error
    if (last_error >= 0) {
      EXPECT_LE(s.relative_l2_error, last_error) << keep;
    }
    last_kept = s.kept;
    last_error = s.relative_l2_error;
    const auto lossy = open_store(dir + "/k.lws");
    const PartHeader& h = lossy->header(0);
    std::vector<int32_t> v(static_cast<size_t>(h.padded_width) * h.padded_height);
    lossy->read(0, 0, Rect{0, 0, h.padded_width, h.padded_height}, v.data(), h.padded_width);
    long long nonzero = 0;
    for (int32_t c : v) nonzero += c != 0;
    EXPECT_EQ(nonzero, s.kept) << keep;
    EXPECT_EQ(s.total, static_cast<long long>(v.size()));
  }
  EXPECT_EQ(last_error, 0);  // keep 1: lossless
}

}  // namespace
}  // namespace lw
