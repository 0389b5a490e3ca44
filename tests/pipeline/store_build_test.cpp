#include "pipeline/store_build.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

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

}  // namespace
}  // namespace lw
