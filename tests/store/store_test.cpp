#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>

#include "common/io_error.h"
#include "store/store.h"
#include "io/image_io.h"
#include "io/slice_source.h"
#include "pipeline/reconstruct.h"
#include "pipeline/store_build.h"
#include "pipeline/transform_build.h"
#include "tests/io/io_test_util.h"

namespace lw {
namespace {

PartHeader header(int w, int h, int levels, int slice, std::vector<std::string> ch = {"Y"}) {
  PartHeader p;
  p.filter = "short-quadratic";
  p.levels = levels;
  p.original_width = p.padded_width = w;
  p.original_height = p.padded_height = h;
  p.pixel_type = PixelType::kFloat;
  p.channels = std::move(ch);
  p.slice = slice;
  p.slice_count = 3;
  return p;
}

// Rows in any order, from several parts: every sample lands where it
// belongs, tiles are written as soon as they fill.
TEST(Store, WriterTakesRowsInAnyOrder) {
  const std::string dir = test::temp_dir("store");
  const std::string path = dir + "/any.exr";
  const int W = 200, H = 130;
  std::vector<std::vector<float>> data(2, std::vector<float>(W * H * 2));
  std::mt19937 rng(1);
  for (auto& d : data)
    for (float& v : d) v = static_cast<float>(rng() % 1000);
  {
    const std::unique_ptr<StoreWriter> out = create_store(path, {header(W, H, 1, 0, {"R", "G"}), header(W, H, 1, 1, {"R", "G"})});
    StoreWriter& w = *out;
    std::vector<int> rows(H * 2 * 2);
    for (size_t i = 0; i < rows.size(); ++i) rows[i] = static_cast<int>(i);
    std::shuffle(rows.begin(), rows.end(), rng);
    for (int r : rows) {
      const int part = r / (2 * H), c = (r / H) % 2, y = r % H;
      // In two runs, to exercise partial rows.
      w.put(part, c, y, 0, 77, data[part].data() + (c * H + y) * W);
      w.put(part, c, y, 77, W - 77, data[part].data() + (c * H + y) * W + 77);
    }
    EXPECT_EQ(w.pending_tiles(), 0u);
    w.commit();
  }
  const auto r = open_store(path);
  ASSERT_EQ(r->parts(), 2);
  for (int p = 0; p < 2; ++p)
    for (int c = 0; c < 2; ++c) {
      std::vector<float> got(W * H);
      r->read(p, c, {0, 0, W, H}, got.data(), W);
      EXPECT_TRUE(std::equal(got.begin(), got.end(), data[p].begin() + c * W * H)) << p << " " << c;
    }
}

TEST(Store, UncommittedWriteLeavesNothing) {
  const std::string dir = test::temp_dir("store_uncommitted");
  { const auto w = create_store(dir + "/half.exr", {header(64, 64, 1, 0)}); }
  EXPECT_FALSE(std::filesystem::exists(dir + "/half.exr"));
  EXPECT_FALSE(test::has_temporaries(dir));
}

// Random access: a context image at level d decodes exactly the tiles of
// the transform's top-left (W>>d) x (H>>d); a query window decodes the
// tiles its footprint overlaps. Both formats: the OpenEXR store (float
// transform, from write_transform) and the compact .lws (the integer
// transform of 8-bit data, from the streamed build).
template <class T>
void expect_reads_only_needed_tiles(const std::string& path) {
  SCOPED_TRACE(path);
  const auto store = open_store(path);
  for (int d : {2, 3, 4, 5}) {
    store->clear_cache();
    store->reset_tiles_read();
    reconstruct_level(*store, 0, d);
    const int tw = ((1024 >> d) + 63) / 64, th = ((768 >> d) + 63) / 64;
    EXPECT_EQ(store->tiles_read(), tw * th) << "level " << d;
  }
  const RoiRequest req{3, 40, 30, 32, 32, 3};
  store->clear_cache();
  store->reset_tiles_read();
  reconstruct_roi(*store, 0, req);
  const RoiReconstructor<T> roi(BalancedScheme::of("short-quadratic"), 1024, 768, 5);
  std::set<std::pair<int, int>> tiles;
  for (const Rect& r : roi.footprint(req, false))
    for (int ty = r.y / 64; ty * 64 < r.y + r.height; ++ty)
      for (int tx = r.x / 64; tx * 64 < r.x + r.width; ++tx) tiles.insert({tx, ty});
  EXPECT_EQ(store->tiles_read(), static_cast<long long>(tiles.size()));
  EXPECT_LT(store->tiles_read(), 12 * 16 / 4);  // far fewer than the image's 192 tiles
}

TEST(Store, ReadsOnlyTheTilesItNeeds) {
  const std::string dir = test::temp_dir("store_tiles");
  const Image img = test::noise_image(1024, 768, {"Y"}, PixelType::kUInt8, 3);
  BuildOptions o;
  o.levels = 5;
  write_transform(dir + "/t.exr", build_transform(img, o, "mem"));
  expect_reads_only_needed_tiles<float>(dir + "/t.exr");
  write_image(dir + "/t.png", img, PixelType::kUInt8);
  StoreBuildOptions so;
  so.build.levels = 5;
  build_store(*open_slices({dir + "/t.png"}), dir + "/t.lws", so);
  expect_reads_only_needed_tiles<int32_t>(dir + "/t.lws");
}

// The store path of a window from a fraction of its coefficients: keep = 1
// is the plain window, with or without the context; less differs; nonsense refused.
TEST(Store, WindowsKeepAFractionOfCoefficients) {
  const std::string dir = test::temp_dir("store_keep");
  const Image img = test::noise_image(256, 256, {"R", "G"}, PixelType::kUInt8, 5);
  BuildOptions o;
  o.levels = 4;
  write_transform(dir + "/t.exr", build_transform(img, o, "mem"));
  const auto store = open_store(dir + "/t.exr");
  const RoiRequest req{3, 4, 4, 16, 16, 2};
  const Image context = reconstruct_level(*store, 0, 3, false);
  const Image all = reconstruct_roi(*store, 0, req), all_ctx = reconstruct_roi(*store, 0, req, context, 1.0);
  const Image some = reconstruct_roi(*store, 0, req, context, 0.1);
  EXPECT_EQ(all.planes, reconstruct_roi(*store, 0, req, 1.0).planes);
  EXPECT_EQ(all.planes, all_ctx.planes);  // the same samples through the same kernels: bit-identical
  EXPECT_NE(some.planes, all_ctx.planes);
  EXPECT_THROW(reconstruct_roi(*store, 0, req, 0.0), IoError);
}

// A one-off window's prefetch (top_rows_only) decodes the tiles its
// rectangles cover only the top of down to their last row, and caches them
// so; a later read that needs more of such a tile decodes it again. Every
// read gives the samples of a whole decode, over many random rectangles,
// with and without the cache emptied between them.
TEST(Store, PrefetchOfTopRowsDecodesOnlyThoseAndStaysExact) {
  const std::string dir = test::temp_dir("store_top_rows");
  const int W = 333, H = 270;
  Image img = test::noise_image(W, H, {"R", "G", "B"}, PixelType::kUInt8, 8);
  for (int c = 0; c < 3; ++c)  // smooth with some noise: several of the codec's modes
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        float& v = img.plane(c)[static_cast<size_t>(y) * W + x];
        v = std::floor(100 + 80 * std::sin(x * 0.03f + c) * std::cos(y * 0.02f) + v / 16);
      }
  write_image(dir + "/t.png", img, PixelType::kUInt8);
  StoreBuildOptions so;
  so.build.levels = 3;
  build_store(*open_slices({dir + "/t.png"}), dir + "/t.lws", so);
  const auto whole = open_store(dir + "/t.lws");
  const PartHeader& h = whole->header(0);
  ASSERT_EQ(h.transform, TransformKind::kInteger);
  const int PW = h.padded_width, PH = h.padded_height, ts = h.tile_size;
  std::vector<std::vector<int32_t>> ref(3, std::vector<int32_t>(static_cast<size_t>(PW) * PH));
  for (int c = 0; c < 3; ++c) whole->read(0, c, {0, 0, PW, PH}, ref[c].data(), PW);
  const auto store = open_store(dir + "/t.lws");
  std::mt19937 rng(21);
  int partial = 0;
  for (int i = 0; i < 200; ++i) {
    if (i % 3 == 0) store->clear_cache();
    const auto rect = [&] {
      const int w = 1 + static_cast<int>(rng() % 150), hh = 1 + static_cast<int>(rng() % 150);
      const int x = static_cast<int>(rng() % (PW - std::min(w, PW) + 1)), y = static_cast<int>(rng() % (PH - std::min(hh, PH) + 1));
      return Rect{x, y, std::min(w, PW), std::min(hh, PH)};
    };
    const Rect a = rect(), b = rect();
    const int c = static_cast<int>(rng() % 3);
    store->prefetch(0, {0, 1, 2}, {a}, /*top_rows_only=*/true);
    // The tiles of a's last tile row hold just the rows a covers of them.
    const int ty = (a.y + a.height - 1) / ts;
    const auto tile = store->cache().lookup<TileSamples>({0, a.x / ts, ty, c});
    ASSERT_TRUE(tile);
    const int th = std::min(ts, PH - ty * ts);
    if (i % 3 == 0) {
      EXPECT_EQ(tile->rows, std::min(th, a.y + a.height - ty * ts));
    }
    partial += tile->rows < th;
    for (const Rect& r : {a, b}) {  // b: a read needing any rows of any tile
      std::vector<int32_t> got(static_cast<size_t>(r.width) * r.height);
      store->read(0, c, r, got.data(), r.width);
      for (int y = 0; y < r.height; ++y)
        ASSERT_TRUE(std::equal(got.begin() + static_cast<size_t>(y) * r.width,
                               got.begin() + static_cast<size_t>(y + 1) * r.width,
                               ref[c].begin() + static_cast<size_t>(r.y + y) * PW + r.x))
            << "rect " << r.x << "," << r.y << " " << r.width << "x" << r.height << " row " << y << " (try " << i << ")";
    }
  }
  EXPECT_GT(partial, 50);  // the cut happened, most times
  // Without top_rows_only, whole tiles.
  store->clear_cache();
  store->prefetch(0, {0}, {{0, 0, 10, 3}});
  EXPECT_EQ(store->cache().lookup<TileSamples>({0, 0, 0, 0})->rows, ts);
}

std::vector<uint8_t> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

// A store read from memory (through OpenEXR's stream over the byte source)
// gives the very samples the file gives, and is named as its source is.
TEST(Store, ReadsFromMemoryAsFromItsFile) {
  const std::string dir = test::temp_dir("store_memory");
  BuildOptions o;
  o.levels = 3;
  const TransformData t = build_transform(test::noise_image(300, 200, {"R", "G", "B"}, PixelType::kUInt8, 4), o, "mem");
  write_transform(dir + "/t.exr", t);
  const auto file = open_store(dir + "/t.exr");
  const auto memory = open_store(std::make_shared<MemoryByteSource>(file_bytes(dir + "/t.exr"), "in-memory.exr"));
  EXPECT_EQ(memory->name(), "in-memory.exr");
  for (int level : {0, 2, 3}) EXPECT_EQ(reconstruct_level(*memory, 0, level).planes, reconstruct_level(*file, 0, level).planes);
  const RoiRequest req{3, 5, 4, 16, 16, 3};
  EXPECT_EQ(reconstruct_roi(*memory, 0, req).planes, reconstruct_roi(*file, 0, req).planes);
  // Not a store at all, from memory: the same refusal as a file gets, naming the source.
  try {
    open_store(std::make_shared<MemoryByteSource>(std::vector<uint8_t>{'h', 'i'}, "two-bytes"));
    ADD_FAILURE() << "opened";
  } catch (const IoError& e) {
    EXPECT_STREQ(e.what(), "two-bytes: not an OpenEXR file or a Lenswave store");
  }
}

TEST(Store, RejectsBadFiles) {
  const std::string dir = test::temp_dir("store_bad");
  const auto fails_with = [](const std::string& path, const std::string& what) {
    try {
      const auto r = open_store(path);
      for (int p = 0; p < r->parts(); ++p) reconstruct_level(*r, p, 0);
      ADD_FAILURE() << path << " opened";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind(path, 0), 0u) << e.what();
    }
  };
  // Absent; not an EXR at all; an EXR that is not a store; truncated; newer version; absurd sizes.
  fails_with(dir + "/absent.exr", "cannot open: No such file");
  std::ofstream(dir + "/text.exr") << "hello";
  fails_with(dir + "/text.exr", "not an OpenEXR file");
  Image plain = test::noise_image(16, 16, {"Y"}, PixelType::kFloat, 1);
  write_image(dir + "/plain.exr", plain, PixelType::kFloat);
  fails_with(dir + "/plain.exr", "not a Lenswave store");
  BuildOptions o;
  o.levels = 3;
  const TransformData t = build_transform(test::noise_image(300, 200, {"Y"}, PixelType::kUInt8, 2), o, "mem");
  write_transform(dir + "/good.exr", t);
  std::ifstream in(dir + "/good.exr", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(dir + "/cut.exr", std::ios::binary) << bytes.substr(0, bytes.size() * 2 / 3);
  fails_with(dir + "/cut.exr", "cannot read");
  TransformData newer = t;
  newer.header.format_version = kStoreFormatVersion + 1;
  write_transform(dir + "/newer.exr", newer);
  fails_with(dir + "/newer.exr", "newer Lenswave");
  TransformData absurd = t;
  absurd.header.original_width = 0;
  write_transform(dir + "/zero.exr", absurd);
  fails_with(dir + "/zero.exr", "impossible sizes");
  absurd = t;
  absurd.header.levels = 29;
  write_transform(dir + "/deep.exr", absurd);
  fails_with(dir + "/deep.exr", "impossible sizes");
}

}  // namespace
}  // namespace lw
