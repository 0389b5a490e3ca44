// The compact store (format 3; format 2 read): exact round trips through the integer
// transform and the coefficient codec, windows equal to the crop of the
// full reconstruction, float input, merge, damaged files, bytes that do not
// depend on the put order, format-2 files, opening from the tail.
#include "store/lws/lws_header.h"
#include "store/lws/lws_store.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <thread>

#include "store/lws/container.h"
#include "common/io_error.h"
#include "pipeline/store_build.h"
#include "pipeline/store_merge.h"
#include "store/store.h"
#include "tests/io/io_test_util.h"
#include "tests/store/counting_byte_source.h"
#include "wavelet/balanced_transform.h"
#include "wavelet/color_transform.h"
#include "wavelet/sizing.h"

namespace lw {
namespace {

// Slices held in memory, as a SliceSource.
class MemorySource : public SliceSource {
 public:
  explicit MemorySource(std::vector<Image> slices) : slices_(std::move(slices)) {
    info_.width = slices_[0].width;
    info_.height = slices_[0].height;
    info_.channels = slices_[0].channel_names;
    info_.pixel_type = slices_[0].pixel_type;
  }
  int count() const override { return static_cast<int>(slices_.size()); }
  const SliceInfo& info() const override { return info_; }
  std::string name(int slice) const override { return "memory slice " + std::to_string(slice); }
  std::unique_ptr<RowReader> open(int slice) const override {
    struct Rows : RowReader {
      const Image& img;
      int y = 0;
      explicit Rows(const Image& i) : img(i) {}
      void next(float* planes) override {
        for (int c = 0; c < img.channels(); ++c)
          std::copy_n(img.plane(c) + static_cast<size_t>(y) * img.width, img.width, planes + static_cast<size_t>(c) * img.width);
        ++y;
      }
    };
    return std::make_unique<Rows>(slices_[slice]);
  }

 private:
  std::vector<Image> slices_;
  SliceInfo info_;
};

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::vector<std::string> channel_names(int n) {
  if (n == 1) return {"Y"};
  if (n == 3) return {"R", "G", "B"};
  return {"R", "G", "B", "A"};
}

// Noise over smooth structure: realistic enough to exercise every coder
// mode, full range so the extremes round-trip too.
Image test_image(int w, int h, int channels, PixelType t, unsigned seed) {
  Image img = test::noise_image(w, h, channel_names(channels), t, seed);
  const double top = pixel_type_max(t);
  for (int c = 0; c < channels; ++c)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        float& v = img.plane(c)[static_cast<size_t>(y) * w + x];
        if ((x / 7 + y / 5 + static_cast<int>(seed)) % 3 != 0)
          v = static_cast<float>(std::floor(top * (0.5 + 0.45 * std::sin(0.1 * x + c) * std::cos(0.07 * y))));
      }
  return img;
}

// Every filter set x 8/16-bit x gray/RGB/RGBA x random sizes x every depth
// the size allows: the compact store gives back every sample bit for bit.
TEST(CompactStore, ExactForEveryFilterBitDepthChannelCountAndDepth) {
  const std::string dir = test::temp_dir("compact_exact");
  std::mt19937 rng(21);
  int n = 0;
  for (const FilterSet& f : filter_sets())
    for (PixelType t : {PixelType::kUInt8, PixelType::kUInt16})
      for (int channels : {1, 3, 4}) {
        const int w = 9 + static_cast<int>(rng() % 90), h = 9 + static_cast<int>(rng() % 70);
        const Image img = test_image(w, h, channels, t, static_cast<unsigned>(n));
        MemorySource src({img});
        const BalancedScheme& s = BalancedScheme::of(f);
        const int most = std::min(max_levels(w, s), max_levels(h, s));
        for (int levels = 1; levels <= most; ++levels, ++n) {
          StoreBuildOptions o;
          o.build.filter = f.name;
          o.build.levels = levels;
          o.build.tile_size = 16 << (rng() % 3);
          const bool ycocg = channels > 1 && n % 2;
          if (ycocg) o.color = ColorTransform::kYCoCgR;
          const std::string path = dir + "/s.lws";
          SCOPED_TRACE(f.name + " " + pixel_type_name(t) + " " + std::to_string(channels) + " channels " +
                       std::to_string(w) + "x" + std::to_string(h) + " L=" + std::to_string(levels));
          build_store(src, path, o);
          const auto store = open_store(path);
          ASSERT_EQ(store->header(0).codec, StoreCodec::kCompact);
          EXPECT_EQ(store->header(0).transform, TransformKind::kInteger);
          EXPECT_EQ(store->header(0).color,
                    channels >= 3 ? (ycocg ? ColorTransform::kYCoCgR : kDefaultColor) : ColorTransform::kNone);
          EXPECT_EQ(store->header(0).value_min, *std::min_element(img.planes.begin(), img.planes.end()));
          EXPECT_EQ(store->header(0).value_max, *std::max_element(img.planes.begin(), img.planes.end()));
          const Image back = reconstruct_level(*store, 0, 0);
          ASSERT_EQ(back.width, w);
          ASSERT_EQ(back.height, h);
          ASSERT_EQ(back.planes, img.planes);
        }
      }
}

// A compact store from memory reads as from its file: the same headers,
// the same exact coefficients.
TEST(CompactStore, ReadsFromMemoryAsFromItsFile) {
  const std::string dir = test::temp_dir("compact_memory");
  MemorySource src({test_image(90, 70, 3, PixelType::kUInt16, 6), test_image(90, 70, 3, PixelType::kUInt16, 7)});
  StoreBuildOptions o;
  o.build.levels = 3;
  build_store(src, dir + "/s.lws", o);
  std::ifstream in(dir + "/s.lws", std::ios::binary);
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), {});
  const auto file = open_store(dir + "/s.lws");
  const auto memory = open_store(std::make_shared<MemoryByteSource>(std::move(bytes), "mem.lws"));
  ASSERT_EQ(memory->parts(), 2);
  for (int p = 0; p < 2; ++p) {
    EXPECT_EQ(to_attributes(memory->header(p)), to_attributes(file->header(p)));
    EXPECT_EQ(reconstruct_level(*memory, p, 0).planes, reconstruct_level(*file, p, 0).planes);
    const int W = file->header(p).padded_width, H = file->header(p).padded_height;
    std::vector<int32_t> a(static_cast<size_t>(W) * H), b(a.size());
    file->read(p, 1, {0, 0, W, H}, a.data(), W);
    memory->read(p, 1, {0, 0, W, H}, b.data(), W);
    EXPECT_EQ(a, b);
  }
}

// The stored coefficients are the in-memory integer transform of the padded,
// colour-transformed slice.
TEST(CompactStore, StoredCoefficientsAreTheIntegerTransform) {
  const std::string dir = test::temp_dir("compact_coeffs");
  const int w = 75, h = 50, L = 3;
  const Image img = test_image(w, h, 3, PixelType::kUInt8, 4);
  MemorySource src({img});
  StoreBuildOptions o;
  o.build.levels = L;
  build_store(src, dir + "/s.lws", o);
  const auto store = open_store(dir + "/s.lws");
  const PartHeader& hd = store->header(0);
  const int PW = hd.padded_width, PH = hd.padded_height;
  const size_t plane = static_cast<size_t>(PW) * PH;
  std::vector<int32_t> want(plane * 3);
  for (int c = 0; c < 3; ++c)
    for (int y = 0; y < PH; ++y)
      for (int x = 0; x < PW; ++x)
        want[c * plane + static_cast<size_t>(y) * PW + x] =
            static_cast<int32_t>(img.plane(c)[static_cast<size_t>(std::min(y, h - 1)) * w + std::min(x, w - 1)]);
  forward_color(hd.color, want.data(), want.data() + plane, want.data() + 2 * plane, plane);
  BalancedTransform2D<int32_t> engine(BalancedScheme::of(hd.filter));
  for (int c = 0; c < 3; ++c) {
    engine.decompose(PlaneView<int32_t>{want.data() + c * plane, PW, PW, PH}, L);
    std::vector<int32_t> got(plane);
    store->read(0, c, {0, 0, PW, PH}, got.data(), PW);
    EXPECT_TRUE(std::equal(got.begin(), got.end(), want.begin() + static_cast<std::ptrdiff_t>(c * plane))) << c;
  }
}

// Windows of a compact store equal the crop of the full reconstruction at
// their level exactly, from the coarsest level and from a context (as the
// viewer asks), also when several threads share one reader and its cache.
TEST(CompactStore, WindowsEqualTheCropExactly) {
  const std::string dir = test::temp_dir("compact_roi");
  const int w = 200, h = 150, L = 4;
  const Image img = test_image(w, h, 3, PixelType::kUInt16, 5);
  MemorySource src({img});
  StoreBuildOptions o;
  o.build.levels = L;
  o.build.tile_size = 32;
  build_store(src, dir + "/s.lws", o);
  const auto store = open_store(dir + "/s.lws");
  const PartHeader& hd = store->header(0);
  std::mt19937 rng(6);
  struct Case {
    RoiRequest req;
    std::vector<float> want;
  };
  std::vector<Case> cases;
  for (int q = 0; q < 12; ++q) {
    const int d = 1 + static_cast<int>(rng() % L), r = static_cast<int>(rng() % (d + 1));
    const int wd = hd.padded_width >> d, ht = hd.padded_height >> d;
    const int ww = 1 + static_cast<int>(rng() % std::min(wd, 12)), wh = 1 + static_cast<int>(rng() % std::min(ht, 12));
    const RoiRequest req{d, static_cast<int>(rng() % (wd - ww + 1)), q % 3 == 0 ? ht - wh : static_cast<int>(rng() % (ht - wh + 1)),
                         ww, wh, r};
    const Image full = reconstruct_level(*store, 0, d - r, false);
    const Image ctx = reconstruct_level(*store, 0, d, false);
    const Image a = reconstruct_roi(*store, 0, req);
    const Image b = reconstruct_roi(*store, 0, req, ctx);
    std::vector<float> want;
    for (int c = 0; c < 3; ++c)
      for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x)
          want.push_back(full.plane(c)[static_cast<size_t>((req.y << r) + y) * full.width + (req.x << r) + x]);
    ASSERT_EQ(a.planes, want) << "window " << q;
    ASSERT_EQ(b.planes, want) << "window " << q << " from its context";
    cases.push_back({req, want});
  }
  store->clear_cache();
  std::vector<std::thread> threads;
  std::atomic<int> wrong{0};
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (size_t i = t; i < cases.size() * 3; i += 4)
        if (reconstruct_roi(*store, 0, cases[i % cases.size()].req).planes != cases[i % cases.size()].want) ++wrong;
    });
  for (std::thread& th : threads) th.join();
  EXPECT_EQ(wrong.load(), 0);
}

// Float input keeps the float transform, bit-exact in the compact store.
TEST(CompactStore, FloatInputKeepsTheFloatTransform) {
  const std::string dir = test::temp_dir("compact_float");
  const Image img = test::noise_image(70, 45, {"Y"}, PixelType::kFloat, 7);
  MemorySource src({img});
  StoreBuildOptions o;
  o.build.levels = 2;
  build_store(src, dir + "/f.lws", o);
  const auto store = open_store(dir + "/f.lws");
  EXPECT_EQ(store->header(0).transform, TransformKind::kFloat);
  const TransformData want = build_transform(img, o.build, "mem");
  const int PW = store->header(0).padded_width, PH = store->header(0).padded_height;
  std::vector<float> got(static_cast<size_t>(PW) * PH);
  store->read(0, 0, {0, 0, PW, PH}, got.data(), PW);
  EXPECT_TRUE(std::equal(got.begin(), got.end(), want.plane(0)));
}

// Slice ranges built apart merge (coded tiles copied) into the whole store.
TEST(CompactStore, RangesMergeIntoTheWholeStore) {
  const std::string dir = test::temp_dir("compact_merge");
  std::vector<Image> slices;
  for (int z = 0; z < 5; ++z) slices.push_back(test_image(40, 24, 1, PixelType::kUInt16, 30 + z));
  MemorySource src(slices);
  StoreBuildOptions o;
  o.build.levels = 2;
  build_store(src, dir + "/all.lws", o);
  o.first_slice = 0, o.last_slice = 1;
  build_store(src, dir + "/a.lws", o);
  o.first_slice = 2, o.last_slice = 4;
  build_store(src, dir + "/b.lws", o);
  merge_stores({dir + "/b.lws", dir + "/a.lws"}, dir + "/m.lws");
  const auto all = open_store(dir + "/all.lws");
  const auto merged = open_store(dir + "/m.lws");
  ASSERT_EQ(merged->parts(), 5);
  for (int z = 0; z < 5; ++z) {
    EXPECT_EQ(merged->header(z).slice, z);
    EXPECT_EQ(reconstruct_level(*merged, z, 0).planes, slices[z].planes);
    EXPECT_EQ(reconstruct_level(*merged, z, 1).planes, reconstruct_level(*all, z, 1).planes);
  }
  EXPECT_EQ(file_bytes(dir + "/m.lws"), file_bytes(dir + "/all.lws"));  // merged = built on one machine
  EXPECT_THROW(merge_stores({dir + "/a.lws"}, dir + "/m.exr"), IoError);
}

// Deterministic stores: the coefficients of a built store, put again row
// piece by row piece in a shuffled order, give the same bytes; so does a
// part-by-part copy (what a merge of parts built elsewhere does).
TEST(CompactStore, BytesComeFromTheContentNotThePutOrder) {
  const std::string dir = test::temp_dir("compact_determinism");
  for (const bool integer : {true, false}) {
    SCOPED_TRACE(integer);
    std::vector<Image> slices = {test_image(150, 90, 3, PixelType::kUInt8, 41), test_image(150, 90, 3, PixelType::kUInt8, 42)};
    if (!integer)
      for (Image& s : slices) s = test::noise_image(150, 90, channel_names(3), PixelType::kFloat, 43);
    MemorySource src(slices);
    StoreBuildOptions o;
    o.build.levels = 3;
    o.build.tile_size = 16;
    const std::string built = dir + "/built.lws";
    build_store(src, built, o);
    const auto store = open_store(built);
    std::vector<PartHeader> headers;
    for (int p = 0; p < store->parts(); ++p) headers.push_back(store->header(p));

    // Every (part, channel, row, piece) in a shuffled order.
    struct Piece {
      int part, channel, y, x, width;
    };
    std::vector<Piece> pieces;
    std::mt19937 rng(5);
    for (int p = 0; p < store->parts(); ++p)
      for (int c = 0; c < static_cast<int>(headers[p].channels.size()); ++c)
        for (int y = 0; y < headers[p].padded_height; ++y)
          for (int x = 0; x < headers[p].padded_width;) {
            const int w = std::min<int>(1 + rng() % 40, headers[p].padded_width - x);
            pieces.push_back({p, c, y, x, w});
            x += w;
          }
    std::shuffle(pieces.begin(), pieces.end(), rng);
    const std::string again = dir + "/again.lws";
    {
      const auto w = create_store(again, headers);
      std::vector<int32_t> ints;
      std::vector<float> floats;
      for (const Piece& q : pieces) {
        const Rect r{q.x, q.y, q.width, 1};
        if (integer) {
          ints.resize(q.width);
          store->read(q.part, q.channel, r, ints.data(), q.width);
          w->put(q.part, q.channel, q.y, q.x, q.width, ints.data());
        } else {
          floats.resize(q.width);
          store->read(q.part, q.channel, r, floats.data(), q.width);
          w->put(q.part, q.channel, q.y, q.x, q.width, floats.data());
        }
      }
      w->commit();
    }
    EXPECT_EQ(file_bytes(again), file_bytes(built));

    const std::string copied = dir + "/copied.lws";
    {
      const auto w = create_store(copied, headers);
      for (int p = store->parts(); p-- > 0;) w->copy_part(p, *store, p);  // any order
      w->commit();
    }
    EXPECT_EQ(file_bytes(copied), file_bytes(built));
  }
}

// Format 2 stays readable: the fuzz corpus's compact stores were written by
// Lenswave 0.1 (format 2); copied into format 3 they decode the same.
TEST(CompactStore, Format2StoresStillReadAndCopyIntoFormat3) {
  const std::string dir = test::temp_dir("compact_format2");
  for (const char* name : {"rgb8.lws", "stack.lws", "f32.lws"}) {
    SCOPED_TRACE(name);
    const std::string old_path = std::string(LENSWAVE_SOURCE_DIR) + "/tests/fuzz/store/corpus/" + name;
    const auto old_store = open_store(old_path);
    EXPECT_EQ(dynamic_cast<const LwsStoreReader&>(*old_store).container().version(), 2u);
    std::vector<PartHeader> headers;
    for (int p = 0; p < old_store->parts(); ++p) headers.push_back(old_store->header(p));
    const std::string new_path = dir + "/" + name;
    {
      const auto w = create_store(new_path, headers);
      for (int p = 0; p < old_store->parts(); ++p) w->copy_part(p, *old_store, p);
      w->commit();
    }
    const auto new_store = open_store(new_path);
    EXPECT_EQ(dynamic_cast<const LwsStoreReader&>(*new_store).container().version(), 3u);
    for (int p = 0; p < old_store->parts(); ++p)
      for (int level = 0; level <= headers[p].levels; ++level)
        EXPECT_EQ(reconstruct_level(*new_store, p, level).planes, reconstruct_level(*old_store, p, level).planes);
  }
}

// open_store knows a format-3 store from its tail and opens it from there:
// no read near the start (a remote source: one suffix request).
TEST(CompactStore, OpeningReadsOnlyTheTail) {
  const std::string dir = test::temp_dir("compact_tail");
  MemorySource src({test_image(512, 512, 3, PixelType::kUInt8, 12)});
  StoreBuildOptions o;
  o.build.levels = 3;
  build_store(src, dir + "/s.lws", o);
  const auto counting = std::make_shared<test::CountingByteSource>(open_byte_source(dir + "/s.lws"));
  ASSERT_GT(counting->size(), 64u << 10);
  const auto store = open_store(counting);
  EXPECT_LE(counting->ranges(), 2u);
  EXPECT_LE(counting->bytes(), (16u << 10) + 8);
  EXPECT_GE(counting->lowest(), counting->size() - (16u << 10));
  EXPECT_EQ(store->header(0).padded_width, 512);
}

// What a build cannot be is refused with a reason, and leaves no file.
TEST(CompactStore, RefusesImpossibleKinds) {
  const std::string dir = test::temp_dir("compact_kinds");
  MemorySource gray({test_image(32, 32, 1, PixelType::kUInt8, 1)});
  MemorySource flt({test::noise_image(32, 32, {"Y"}, PixelType::kFloat, 1)});
  const auto fails = [&](const SliceSource& s, const std::string& out, std::optional<TransformKind> transform,
                         std::optional<ColorTransform> color, const std::string& needle) {
    StoreBuildOptions o;
    o.transform = transform;
    o.color = color;
    try {
      build_store(s, dir + "/" + out, o);
      ADD_FAILURE() << out << " was built";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(dir + "/" + out));
  };
  fails(gray, "x.exr", TransformKind::kInteger, std::nullopt, "needs a .lws store");
  fails(flt, "x.lws", TransformKind::kInteger, std::nullopt, "needs 8- or 16-bit integer input");
  fails(gray, "x.lws", std::nullopt, ColorTransform::kRct, "needs RGB(A) input");
  fails(gray, "x.png", std::nullopt, std::nullopt, "stores are named .lws");
  EXPECT_FALSE(test::has_temporaries(dir));
}

// A damaged coded tile, or an index that points outside the file, is a
// one-line error naming the file, never a crash.
TEST(CompactStore, DamagedFilesAreOneLineErrors) {
  const std::string dir = test::temp_dir("compact_damage");
  MemorySource src({test_image(64, 64, 1, PixelType::kUInt8, 9)});
  StoreBuildOptions o;
  o.build.levels = 2;
  build_store(src, dir + "/s.lws", o);
  std::string bytes;
  {
    std::ifstream in(dir + "/s.lws", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const auto write = [&](const std::string& name, const std::string& b) {
    std::ofstream(dir + "/" + name, std::ios::binary) << b;
    return dir + "/" + name;
  };
  const auto one_line_error = [&](const std::string& path) {
    try {
      const auto store = open_store(path);
      reconstruct_level(*store, 0, 0);
      return std::string("no error");
    } catch (const IoError& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
      EXPECT_EQ(m.rfind(path, 0), 0u) << m;
      return m;
    }
  };
  std::string flipped = bytes;
  flipped[40] ^= 0x5a;  // inside the first coded tile
  EXPECT_NE(one_line_error(write("flip.lws", flipped)).find("corrupt"), std::string::npos);
  EXPECT_NE(one_line_error(write("cut.lws", bytes.substr(0, bytes.size() / 2))), "no error");
  EXPECT_NE(one_line_error(write("cut2.lws", bytes.substr(0, bytes.size() - 3))), "no error");
  // Coded bytes that pass the checksum but are not a tile: the codec says so.
  ContainerReader good(open_byte_source(dir + "/s.lws"));
  {
    ContainerWriter w(dir + "/junk.lws", {{good.attributes(0), good.tiles_x(0), good.tiles_y(0), good.channels(0)}});
    const uint8_t junk[] = {1, 0xff, 0xff, 0xff, 0xff, 0x0f, 7, 7};
    for (int ty = 0; ty < good.tiles_y(0); ++ty)
      for (int tx = 0; tx < good.tiles_x(0); ++tx) w.put(0, tx, ty, 0, junk, sizeof junk);
    w.commit();
  }
  EXPECT_NE(one_line_error(dir + "/junk.lws").find("corrupt"), std::string::npos);
}

}  // namespace
}  // namespace lw
