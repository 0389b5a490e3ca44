#include "pipeline/store_build.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include "common/io_error.h"
#include "pipeline/store_merge.h"
#include "store/store.h"
#include "pipeline/reconstruct.h"
#include "pipeline/transform_build.h"
#include "wavelet/filter_set.h"
#include "wavelet/sizing.h"
#include "tests/io/io_test_util.h"
#include "wavelet/balanced_transform.h"

namespace lw {
namespace {

std::string make_stack(const std::string& dir, int slices, int w, int h, PixelType t, int channels = 1) {
  std::filesystem::create_directories(dir);
  for (int z = 0; z < slices; ++z) {
    const std::vector<std::string> ch = channels == 1 ? std::vector<std::string>{"Y"} : std::vector<std::string>{"R", "G", "B"};
    write_image(dir + "/s" + std::to_string(z) + ".png", test::noise_image(w, h, ch, t, 100 + z), t);
  }
  return dir;
}

// The streamed store holds exactly the in-memory transform of each padded
// slice, and every slice comes back bit for bit.
TEST(StoreBuild, StreamedStoreEqualsInMemoryTransform) {
  const std::string dir = test::temp_dir("build");
  const std::string stack = make_stack(dir + "/stack", 3, 75, 50, PixelType::kUInt8, 3);
  const auto src = open_slices({stack});
  StoreBuildOptions o;
  o.build.levels = 3;
  o.build.filter = "cubic-inverse-powers";
  build_store(*src, dir + "/s.exr", o);
  const auto store = open_store(dir + "/s.exr");
  ASSERT_EQ(store->parts(), 3);
  for (int z = 0; z < 3; ++z) {
    const Image img = read_image(stack + "/s" + std::to_string(z) + ".png");
    const TransformData want = build_transform(img, o.build, "mem");
    const PartHeader& h = store->header(z);
    EXPECT_EQ(h.slice, z);
    EXPECT_EQ(h.padded_width, 80);
    EXPECT_EQ(h.value_min, *std::min_element(img.planes.begin(), img.planes.end()));
    for (int c = 0; c < 3; ++c) {
      std::vector<float> got(80 * 56);
      store->read(z, c, {0, 0, 80, 56}, got.data(), 80);
      EXPECT_TRUE(std::equal(got.begin(), got.end(), want.plane(c))) << z << " " << c;
    }
    const Image back = reconstruct_level(*store, z, 0);
    for (size_t i = 0; i < img.planes.size(); ++i) ASSERT_EQ(std::nearbyint(back.planes[i]), img.planes[i]);
  }
}

// Ranges built apart and merged equal the store built at once.
TEST(StoreBuild, RangesMergeIntoTheWholeStore) {
  const std::string dir = test::temp_dir("merge");
  const std::string stack = make_stack(dir + "/stack", 5, 40, 24, PixelType::kUInt16);
  const auto src = open_slices({stack});
  StoreBuildOptions o;
  o.build.levels = 2;
  build_store(*src, dir + "/all.exr", o);
  o.first_slice = 3;
  o.last_slice = 4;
  build_store(*src, dir + "/b.exr", o);
  o.first_slice = 0;
  o.last_slice = 2;
  build_store(*src, dir + "/a.exr", o);
  const MergeResult m = merge_stores({dir + "/b.exr", dir + "/a.exr"}, dir + "/merged.exr");
  EXPECT_EQ(m.slices, 5);
  const auto all = open_store(dir + "/all.exr");
  const auto merged = open_store(dir + "/merged.exr");
  ASSERT_EQ(merged->parts(), 5);
  for (int z = 0; z < 5; ++z) {
    EXPECT_EQ(merged->header(z).slice, z);
    std::vector<float> x(40 * 24), y(40 * 24);
    all->read(z, 0, {0, 0, 40, 24}, x.data(), 40);
    merged->read(z, 0, {0, 0, 40, 24}, y.data(), 40);
    EXPECT_EQ(x, y);
  }
  EXPECT_THROW(merge_stores({dir + "/a.exr", dir + "/all.exr"}, dir + "/dup.exr"), IoError);  // slice twice
  EXPECT_FALSE(std::filesystem::exists(dir + "/dup.exr"));
}

TEST(StoreBuild, RefusesNonFiniteUnlessAllowed) {
  const std::string dir = test::temp_dir("nan");
  Image img = test::noise_image(32, 32, {"Y"}, PixelType::kFloat, 4);
  img.planes[33] = std::nanf("");
  write_image(dir + "/nan.exr", img, PixelType::kFloat);
  const auto src = open_slices({dir + "/nan.exr"});
  StoreBuildOptions o;
  try {
    build_store(*src, dir + "/out.exr", o);
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("NaN"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("nan.exr"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/out.exr"));
  o.allow_nonfinite = true;
  EXPECT_NO_THROW(build_store(*src, dir + "/out.exr", o));
  // Issue 11: also off the streaming path (resampling, other layouts).
  for (const char* fit : {"pad", "resample"})
    for (const char* layout : {"balanced", "standard"}) {
      StoreBuildOptions p = o;
      p.build.fit = parse_fit(fit);
      p.build.layout = parse_layout(layout);
      EXPECT_NO_THROW(build_store(*src, dir + "/out_" + fit + layout + ".exr", p)) << fit << " " << layout;
      p.allow_nonfinite = false;
      EXPECT_THROW(build_store(*src, dir + "/no_" + fit + layout + ".exr", p), IoError) << fit << " " << layout;
    }
}

// Issue 11: finite floats the float transform would overflow are refused,
// naming the limit, on every build path; values below it build and verify.
TEST(StoreBuild, RefusesMagnitudesTheFloatTransformWouldOverflow) {
  const std::string dir = test::temp_dir("huge");
  Image img = test::noise_image(64, 48, {"Y"}, PixelType::kFloat, 5);
  img.planes[100] = 3e38f;
  write_image(dir + "/huge.exr", img, PixelType::kFloat);
  const auto src = open_slices({dir + "/huge.exr"});
  for (const char* fit : {"pad", "resample"}) {
    StoreBuildOptions o;
    o.build.fit = parse_fit(fit);
    try {
      build_store(*src, dir + "/out.exr", o);
      FAIL() << fit;
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("takes magnitudes up to"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("huge.exr"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(dir + "/out.exr"));
  }
  // Just under the limit builds, and comes back finite.
  const double limit = largest_float_input(find_filter_set(default_filter_name()), 2);
  img.planes[100] = static_cast<float>(limit * 0.99);
  write_image(dir + "/big.exr", img, PixelType::kFloat);
  StoreBuildOptions o;
  o.build.levels = 2;
  build_store(*open_slices({dir + "/big.exr"}), dir + "/big_store.exr", o);
  const auto r = open_store(dir + "/big_store.exr");
  const Image back = reconstruct_level(*r, 0, 0);
  for (float v : back.planes) ASSERT_TRUE(std::isfinite(v));
  EXPECT_NEAR(back.planes[100] / img.planes[100], 1.0, 1e-4);
}

TEST(StoreBuild, BadRequestsLeaveNoOutput) {
  const std::string dir = test::temp_dir("badbuild");
  const std::string stack = make_stack(dir + "/stack", 2, 32, 32, PixelType::kUInt8);
  const auto src = open_slices({stack});
  StoreBuildOptions o;
  o.build.levels = 7;  // 32 >> 7 = 0
  EXPECT_THROW(build_store(*src, dir + "/x.exr", o), IoError);
  o.build.levels = 2;
  o.first_slice = 1;
  o.last_slice = 5;  // only 2 slices
  EXPECT_THROW(build_store(*src, dir + "/x.exr", o), IoError);
  o.first_slice = 0;
  o.last_slice = -1;
  EXPECT_THROW(build_store(*src, dir + "/missing_dir/x.exr", o), IoError);  // unwritable
  EXPECT_FALSE(std::filesystem::exists(dir + "/x.exr"));
  EXPECT_FALSE(test::has_temporaries(dir));
}

TEST(StoreBuild, SliceRanges) {
  int a, b;
  parse_slice_range("3-7", &a, &b);
  EXPECT_EQ(a, 3);
  EXPECT_EQ(b, 7);
  parse_slice_range("4", &a, &b);
  EXPECT_EQ(b, 4);
  EXPECT_THROW(parse_slice_range("7-3", &a, &b), std::invalid_argument);
}

// The command line's and Python's words become the options' enums; a word
// that is none of them is refused naming the output, with the message the
// build gave when the options were strings.
TEST(StoreBuild, ChoicesParsedFromWords) {
  StoreBuildOptions o;
  parse_store_choices("piz", "exr", "float", "none", "s.exr", &o);
  EXPECT_EQ(o.compression, ExrCompression::kPiz);
  EXPECT_EQ(o.codec, StoreCodec::kExr);
  EXPECT_EQ(o.transform, TransformKind::kFloat);
  EXPECT_EQ(o.color, ColorTransform::kNone);  // asked for, not chosen
  parse_store_choices("zip", "", "", "", "s.lws", &o);
  EXPECT_FALSE(o.codec || o.transform || o.color);
  const auto message = [&](const char* compression, const char* codec, const char* transform, const char* color) {
    try {
      parse_store_choices(compression, codec, transform, color, "s.lws", &o);
    } catch (const IoError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(message("x", "", "", ""), "s.lws: unknown compression 'x' (zip, zips, piz, none)");
  EXPECT_EQ(message("zip", "x", "", ""), "s.lws: unknown codec 'x' (lw: the compact store, exr: float32 OpenEXR)");
  EXPECT_EQ(message("zip", "", "x", ""), "s.lws: unknown transform 'x' (integer, float)");
  EXPECT_EQ(message("zip", "", "", "x"), "s.lws: unknown colour transform 'x' (known: rct, ycocg-r, none)");
}


std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Issue 20: standard and nonstandard layouts and --fit resample stream; the
// store is byte for byte the one each slice built whole in memory gives
// (the reference path), for random sizes, filter sets, depths, layouts,
// fits, gray and RGB, integer and float input, .lws and .exr, and the
// OpenEXR build's tile part next to the output is gone afterwards.
TEST(StoreBuild, StreamedLayoutsEqualTheWholeSliceBuild) {
  const std::string dir = test::temp_dir("layouts");
  std::mt19937 rng(2020);
  const std::vector<FilterSet>& sets = filter_sets();
  int built = 0;
  for (int t = 0; t < 24; ++t) {
    const int w = 24 + static_cast<int>(rng() % 180), h = 24 + static_cast<int>(rng() % 180);
    const PixelType type = t % 3 == 0 ? PixelType::kFloat : t % 3 == 1 ? PixelType::kUInt8 : PixelType::kUInt16;
    const int channels = (t / 3) % 2 ? 3 : 1;
    const std::string case_dir = dir + "/" + std::to_string(t);
    std::filesystem::create_directories(case_dir);
    const std::string input = case_dir + (type == PixelType::kFloat ? "/in.exr" : "/in.png");
    const std::vector<std::string> names = channels == 1 ? std::vector<std::string>{"Y"} : std::vector<std::string>{"R", "G", "B"};
    write_image(input, test::noise_image(w, h, names, type, 7 + t), type);
    const auto src = open_slices({input});
    StoreBuildOptions o;
    const FilterSet& f = sets[rng() % sets.size()];
    o.build.filter = f.name;
    o.build.layout = t % 4 == 3 ? Layout::kBalanced : (t % 2 ? Layout::kNonstandard : Layout::kStandard);
    o.build.fit = o.build.layout == Layout::kBalanced || rng() % 2 ? Fit::kResample : Fit::kPad;
    const int most = default_levels(w, h, f.name, type);
    if (most < 1) continue;  // too small for this filter set
    o.build.levels = 1 + static_cast<int>(rng() % most);
    o.build.tile_size = rng() % 2 ? 16 : 32;
    const std::string ext = t % 5 < 2 ? ".exr" : ".lws";
    const std::string what = std::string(layout_name(o.build.layout)) + " " + fit_name(o.build.fit) + " " + f.name +
                             " L=" + std::to_string(o.build.levels) + " " + std::to_string(w) + "x" +
                             std::to_string(h) + "x" + std::to_string(channels) + " " + pixel_type_name(type) + ext;
    build_store(*src, case_dir + "/streamed" + ext, o);
    o.whole_slices = true;
    build_store(*src, case_dir + "/whole" + ext, o);
    const std::string a = file_bytes(case_dir + "/streamed" + ext), b = file_bytes(case_dir + "/whole" + ext);
    EXPECT_FALSE(a.empty()) << what;
    EXPECT_TRUE(a == b) << what << ": " << a.size() << " vs " << b.size() << " bytes";
    int files = 0;
    for (const auto& e : std::filesystem::directory_iterator(case_dir)) files += e.is_regular_file();
    EXPECT_EQ(files, 3) << what;  // the input and the two stores, no tile part left
    ++built;
  }
  EXPECT_GE(built, 20);  // few sizes too small for their filter set
}

// Several slices built in parallel, each streamed into an OpenEXR store
// through its own tile part: every part's tiles equal the whole build's.
TEST(StoreBuild, StreamedLayoutSlicesInParallel) {
  const std::string dir = test::temp_dir("layout_slices");
  const std::string stack = make_stack(dir + "/stack", 4, 70, 45, PixelType::kUInt8, 3);
  const auto src = open_slices({stack});
  StoreBuildOptions o;
  o.build.levels = 2;
  o.build.layout = Layout::kStandard;
  o.build.fit = Fit::kResample;
  o.build.threads = 4;
  build_store(*src, dir + "/streamed.exr", o);
  o.whole_slices = true;
  build_store(*src, dir + "/whole.exr", o);
  const auto a = open_store(dir + "/streamed.exr"), b = open_store(dir + "/whole.exr");
  ASSERT_EQ(a->parts(), 4);
  for (int z = 0; z < 4; ++z) {
    const PartHeader& h = b->header(z);
    for (int c = 0; c < 3; ++c) {
      std::vector<float> x(static_cast<size_t>(h.padded_width) * h.padded_height), y(x.size());
      a->read(z, c, {0, 0, h.padded_width, h.padded_height}, x.data(), h.padded_width);
      b->read(z, c, {0, 0, h.padded_width, h.padded_height}, y.data(), h.padded_width);
      EXPECT_EQ(std::memcmp(x.data(), y.data(), sizeof(float) * x.size()), 0) << z << " " << c;
    }
  }
  EXPECT_FALSE(test::has_temporaries(dir));
  EXPECT_FALSE(std::filesystem::exists(dir + "/streamed.exr.slice0.tiles"));
}

}  // namespace
}  // namespace lw
