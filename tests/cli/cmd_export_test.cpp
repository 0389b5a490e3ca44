// `lenswave export STORE -o out.tif`: a Cloud Optimized GeoTIFF that GDAL's
// own tools read back: gdalinfo's overview count and sizes and geotransform,
// GDAL's COG validation (validate_cloud_optimized_geotiff.py, python3-gdal),
// the full image equal to the input and each overview equal to the store's
// level (`reconstruct --level K`); refusals in one line, nothing
// half-written, and GDAL loaded only by the commands that use it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "io/gdal_io.h"
#include "io/image_io.h"
#include "io/slice_source.h"
#include "store/store.h"
#include "tests/io/gdal_test_util.h"
#include "tests/test_util.h"

namespace lw {
namespace {

std::pair<int, std::string> run(const std::string& args) {
  return test::run_command(std::string(LENSWAVE_BIN) + " " + args);
}

std::string dir() {
  static const std::string d = test::temp_dir("cli_export");
  return d;
}

Image noise(int w, int h, std::vector<std::string> ch, PixelType t, unsigned seed) {
  Image img;
  img.width = w;
  img.height = h;
  img.channel_names = std::move(ch);
  img.pixel_type = t;
  img.planes.resize(static_cast<size_t>(w) * h * img.channels());
  std::mt19937 rng(seed);
  // Smooth plus noise, so the levels are not flat.
  for (int c = 0; c < img.channels(); ++c)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const double v = 0.5 + 0.3 * std::sin(x * 0.07 + c) * std::cos(y * 0.05) + 0.1 * (rng() % 1000) / 1000.0;
        img.plane(c)[static_cast<size_t>(y) * w + x] =
            is_integer(t) ? static_cast<float>(std::floor(v * pixel_type_max(t))) : static_cast<float>(v * 100 - 20);
      }
  return img;
}

nlohmann::json gdalinfo(const std::string& path) {
  const auto r = test::run_command("gdalinfo -json " + path + " 2>/dev/null");
  EXPECT_EQ(r.first, 0) << r.second;
  return nlohmann::json::parse(r.second, nullptr, false);
}

// Level `level` of the COG `path` (0: the full image; k: overview k, the
// k+1-th directory), band after band, as floats.
std::vector<float> cog_level(const std::string& path, int level, int* w, int* h) {
  auto ds = gdal_backend().open(level == 0 ? path : "GTIFF_DIR:" + std::to_string(level + 1) + ":" + path);
  const GdalDatasetInfo& i = ds->info();
  *w = i.width;
  *h = i.height;
  std::vector<int> bands;
  for (size_t b = 1; b <= i.band_names.size(); ++b) bands.push_back(static_cast<int>(b));
  std::vector<float> out(static_cast<size_t>(i.width) * i.height * bands.size());
  ds->read(0, 0, i.width, i.height, bands, PixelType::kFloat, out.data());
  return out;
}

// The store's level `level` as the COG holds it: reconstruct --level (level
// 0 in the input's type, the others float32), and for an integer type
// rounded and clamped to it.
std::vector<float> store_level(const std::string& store, int level, PixelType type) {
  const std::string exr = dir() + "/level" + std::to_string(level) + ".tif";
  const auto r = run("reconstruct " + store + " --level " + std::to_string(level) + " -o " + exr);
  EXPECT_EQ(r.first, 0) << r.second;
  Image img = read_image(exr);
  if (is_integer(type))
    for (float& v : img.planes)
      v = std::clamp(std::nearbyint(v), static_cast<float>(pixel_type_min(type)), static_cast<float>(pixel_type_max(type)));
  return img.planes;
}

bool no_temporaries() {
  for (auto& e : std::filesystem::directory_iterator(dir()))
    if (e.path().string().find(".tmp-") != std::string::npos) return false;
  return true;
}

// Builds `store` from a GeoTIFF of noise() (UTM 33N, 10 m pixels).
void geotiff_store(const std::string& name, int w, int h, std::vector<std::string> ch, PixelType t,
                   const std::string& build_flags, std::string* store) {
  const std::string src = dir() + "/" + name + "_plain.tif", tif = dir() + "/" + name + ".tif";
  write_image(src, noise(w, h, ch, t, 3), t);
  test::run_ok("gdal_translate -q -of GTiff -a_srs EPSG:32633 -a_ullr 500000 4650000 " + std::to_string(500000 + 10 * w) + " " +
     std::to_string(4650000 - 10 * h) + " " + src + " " + tif);
  *store = dir() + "/" + name + (build_flags.find("exr") != std::string::npos ? ".exr" : ".lws");
  const auto r = run("build " + tif + " -o " + *store + " --quiet " + build_flags);
  ASSERT_EQ(r.first, 0) << r.second;
}

void expect_cog_of(const std::string& store, const std::string& cog, PixelType type) {
  const auto reader = open_store(store);
  const PartHeader& h = reader->header(0);
  const nlohmann::json j = gdalinfo(cog);
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["size"], nlohmann::json::array({h.original_width, h.original_height}));
  EXPECT_EQ(j["geoTransform"], nlohmann::json::array({500000, 10, 0, 4650000, 0, -10}));
  EXPECT_NE(j["coordinateSystem"]["wkt"].get<std::string>().find("UTM zone 33N"), std::string::npos);
  EXPECT_EQ(j["metadata"]["IMAGE_STRUCTURE"]["LAYOUT"], "COG");
  const nlohmann::json& bands = j["bands"];
  ASSERT_EQ(bands.size(), h.channels.size());
  for (const auto& b : bands) {
    ASSERT_EQ(b["overviews"].size(), static_cast<size_t>(h.levels));
    for (int k = 1; k <= h.levels; ++k) {
      const int w = (h.original_width + (1 << k) - 1) >> k, hh = (h.original_height + (1 << k) - 1) >> k;
      EXPECT_EQ(b["overviews"][k - 1]["size"], nlohmann::json::array({w, hh})) << "overview " << k;
    }
  }
  // GDAL's own COG validation.
  const auto v = test::run_command("/usr/bin/python3 -m osgeo_utils.samples.validate_cloud_optimized_geotiff " + cog);
  EXPECT_EQ(v.first, 0) << "validate_cloud_optimized_geotiff (python3-gdal): " << v.second;
  EXPECT_NE(v.second.find("is a valid cloud optimized GeoTIFF"), std::string::npos) << v.second;
  // Level 0 in the input's own type and values; the overviews are the
  // store's levels, not GDAL's resampling.
  for (int k = 0; k <= h.levels; ++k) {
    int w = 0, hh = 0;
    const std::vector<float> got = cog_level(cog, k, &w, &hh);
    const LevelExtent e = original_extent(h, k);
    EXPECT_EQ(w, e.width);
    EXPECT_EQ(hh, e.height);
    EXPECT_EQ(got, store_level(store, k, type)) << "level " << k;
  }
}

TEST(CliExport, CogHoldsTheStoreLevelsAsOverviews) {
  test::need_tool("gdal_translate");
  test::need_tool("gdalinfo");
  std::string store;
  geotiff_store("rgb", 203, 150, {"R", "G", "B"}, PixelType::kUInt8, "", &store);
  const std::string cog = dir() + "/rgb_cog.tif";
  const auto r = run("export " + store + " -o " + cog + " --quiet");
  ASSERT_EQ(r.first, 0) << r.second;
  expect_cog_of(store, cog, PixelType::kUInt8);
  // Level 0 is the input, bit for bit.
  int w, h;
  const std::vector<float> base = cog_level(cog, 0, &w, &h);
  const auto in = open_slices({dir() + "/rgb.tif"});
  std::vector<float> want;
  for (int c = 0; c < 3; ++c) {
    const std::vector<float> p = read_slice_channel(*in, 0, c);
    want.insert(want.end(), p.begin(), p.end());
  }
  EXPECT_EQ(base, want);
  EXPECT_TRUE(no_temporaries());
}

TEST(CliExport, FloatAndSixteenBitStores) {
  test::need_tool("gdal_translate");
  test::need_tool("gdalinfo");
  std::string f, u;
  geotiff_store("float", 77, 130, {"Y"}, PixelType::kFloat, "--codec exr --filter bior2.2", &f);
  ASSERT_EQ(run("export " + f + " -o " + dir() + "/float_cog.tif --quiet --compression zstd --tile-size 64").first, 0);
  expect_cog_of(f, dir() + "/float_cog.tif", PixelType::kFloat);
  EXPECT_EQ(gdalinfo(dir() + "/float_cog.tif")["bands"][0]["type"], "Float32");
  EXPECT_EQ(gdalinfo(dir() + "/float_cog.tif")["metadata"]["IMAGE_STRUCTURE"]["COMPRESSION"], "ZSTD");
  // The float transform of 16-bit data: overviews rounded to uint16.
  geotiff_store("u16", 96, 64, {"Y"}, PixelType::kUInt16, "--transform float --filter short-quadratic", &u);
  ASSERT_EQ(run("export " + u + " -o " + dir() + "/u16_cog.tif --quiet").first, 0);
  expect_cog_of(u, dir() + "/u16_cog.tif", PixelType::kUInt16);
  EXPECT_EQ(gdalinfo(dir() + "/u16_cog.tif")["bands"][0]["type"], "UInt16");
}

void expect_one_line(const std::pair<int, std::string>& r, const std::string& reason) {
  EXPECT_NE(r.first, 0) << r.second;
  EXPECT_EQ(std::count(r.second.begin(), r.second.end(), '\n'), 1) << r.second;
  EXPECT_NE(r.second.find(reason), std::string::npos) << "want '" << reason << "' in: " << r.second;
  EXPECT_EQ(r.second.rfind("lenswave: export: ", 0), 0u) << r.second;
}

TEST(CliExport, RefusalsAreOneLineAndLeaveNothing) {
  const std::string png = dir() + "/plain.png", s = dir() + "/plain.lws";
  write_image(png, noise(40, 30, {"Y"}, PixelType::kUInt8, 1), PixelType::kUInt8);
  ASSERT_EQ(run("build " + png + " -o " + s + " --quiet").first, 0);
  expect_one_line(run("export " + s + " -o " + dir() + "/x.png"), "x.png: the output's extension");
  expect_one_line(run("export " + dir() + "/missing.lws -o " + dir() + "/x.tif"), "missing.lws");
  expect_one_line(run("export " + s + " -o " + dir() + "/x.tif --slice 3"), "plain.lws");
  expect_one_line(run("export " + s + " -o " + s), "plain.lws");
  // Two slices, and a GeoTIFF holds one: --slice says which.
  write_image(dir() + "/s1.png", noise(40, 30, {"Y"}, PixelType::kUInt8, 2), PixelType::kUInt8);
  ASSERT_EQ(run("build " + png + " " + dir() + "/s1.png -o " + dir() + "/two.lws --quiet").first, 0);
  expect_one_line(run("export " + dir() + "/two.lws -o " + dir() + "/x.tif"), "give --slice");
  EXPECT_FALSE(std::filesystem::exists(dir() + "/x.tif"));
  const auto r = run("export " + dir() + "/two.lws -o " + dir() + "/s1.tif --slice 1 --quiet");
  ASSERT_EQ(r.first, 0) << r.second;
  int w, h;
  EXPECT_EQ(cog_level(dir() + "/s1.tif", 0, &w, &h), read_image(dir() + "/s1.png").planes);
  EXPECT_TRUE(no_temporaries());
}

TEST(CliExport, HelpExplainsAndOnlyGdalCommandsLoadGdal) {
  const auto help = run("export --help");
  EXPECT_EQ(help.first, 0);
  EXPECT_NE(help.second.find("Cloud Optimized GeoTIFF"), std::string::npos) << help.second;
  EXPECT_NE(help.second.find("phase"), std::string::npos) << help.second;
  const std::string png = dir() + "/startup.png", s = dir() + "/startup.lws";
  write_image(png, noise(40, 30, {"Y"}, PixelType::kUInt8, 1), PixelType::kUInt8);
  ASSERT_EQ(run("build " + png + " -o " + s + " --quiet").first, 0);
  // The dynamic loader lists every library it loads (dlopen included).
  const auto maps = [](const std::string& lib, const std::string& args) {
    const auto r = test::run_command("LD_DEBUG=files " + std::string(LENSWAVE_BIN) + " " + args);
    return r.second.find(lib) != std::string::npos;
  };
  EXPECT_FALSE(maps("libgdal.so", "info " + s));
  EXPECT_FALSE(maps("libgdal.so", "reconstruct " + s + " --level 1 -o " + dir() + "/l1.exr"));
  // Debian's OpenImageIO loads libgdal itself (through OpenCV): a PNG
  // build does not load Lenswave's GDAL module, all the same.
  EXPECT_FALSE(maps("liblenswave_gdal.so", "build " + png + " -o " + dir() + "/again.lws --quiet"));
  EXPECT_TRUE(maps("liblenswave_gdal.so", "export " + s + " -o " + dir() + "/startup.tif --quiet"));
}

}  // namespace
}  // namespace lw
