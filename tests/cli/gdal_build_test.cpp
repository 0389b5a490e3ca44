// `lenswave build` of GDAL datasets (issue 22 item 4): a VRT of four GeoTIFF
// tiles built with gdalbuildvrt gives the same store as the mosaicked
// GeoTIFF (every header value but the source name, every coefficient), with
// the VRT's geotransform; --band picks bands, and verify takes the same.
#include <gtest/gtest.h>

#include <array>
#include <nlohmann/json.hpp>

#include "io/image_io.h"
#include "store/store.h"
#include "tests/io/gdal_test_util.h"
#include "tests/test_util.h"

namespace lw {
namespace {

std::pair<int, std::string> run(const std::string& args) {
  return test::run_command(std::string(LENSWAVE_BIN) + " " + args);
}

std::string dir() {
  static const std::string d = test::temp_dir("cli_gdal_build");
  return d;
}

// Every coefficient of every channel of every part, exact.
template <class T>
std::vector<T> coefficients(const StoreReader& s) {
  std::vector<T> out;
  for (int p = 0; p < s.parts(); ++p) {
    const PartHeader& h = s.header(p);
    std::vector<T> plane(static_cast<size_t>(h.padded_width) * h.padded_height);
    for (size_t c = 0; c < h.channels.size(); ++c) {
      s.read(p, static_cast<int>(c), Rect{0, 0, h.padded_width, h.padded_height}, plane.data(), h.padded_width);
      out.insert(out.end(), plane.begin(), plane.end());
    }
  }
  return out;
}

void expect_same_store(const std::string& a, const std::string& b) {
  const auto sa = open_store(a), sb = open_store(b);
  ASSERT_EQ(sa->parts(), sb->parts());
  PartHeader ha = sa->header(0), hb = sb->header(0);
  EXPECT_NE(ha.source, hb.source);
  hb.source = ha.source;
  EXPECT_EQ(format_georef(ha.geo), format_georef(hb.geo));
  EXPECT_EQ(ha.channels, hb.channels);
  EXPECT_EQ(ha.pixel_type, hb.pixel_type);
  EXPECT_EQ(ha.levels, hb.levels);
  EXPECT_EQ(ha.value_min, hb.value_min);
  EXPECT_EQ(ha.value_max, hb.value_max);
  EXPECT_EQ(ha.color, hb.color);
  EXPECT_EQ(ha.transform, hb.transform);
  if (ha.transform == TransformKind::kInteger) EXPECT_EQ(coefficients<int32_t>(*sa), coefficients<int32_t>(*sb));
  else EXPECT_EQ(coefficients<float>(*sa), coefficients<float>(*sb));
}

TEST(CliGdalBuild, VrtOfFourTilesGivesTheStoreOfTheMosaic) {
  for (const char* tool : {"gdal_translate", "gdalbuildvrt", "gdalinfo"})
    ASSERT_EQ(test::run_command(std::string("command -v ") + tool).first, 0) << tool << " is missing: install gdal-bin";
  const int w = 230, h = 170, sx = 117, sy = 64;
  const std::string png = dir() + "/scene.png", tif = dir() + "/scene.tif", vrt = dir() + "/scene.vrt";
  Image img;
  img.width = w;
  img.height = h;
  img.channel_names = {"R", "G", "B"};
  img.pixel_type = PixelType::kUInt8;
  img.planes.resize(static_cast<size_t>(w) * h * 3);
  for (size_t i = 0; i < img.planes.size(); ++i) img.planes[i] = static_cast<float>((i * 7919 + (i / w) * 13) % 256);
  write_image(png, img, PixelType::kUInt8);
  test::run_ok("gdal_translate -q -of GTiff -a_srs EPSG:32633 -a_ullr 500000 4650000 502300 4648300 " + png + " " + tif);
  std::string tiles;
  int n = 0;
  for (const auto& [x, y, tw, th] : {std::array<int, 4>{0, 0, sx, sy}, {sx, 0, w - sx, sy}, {0, sy, sx, h - sy},
                                     {sx, sy, w - sx, h - sy}}) {
    const std::string t = dir() + "/tile" + std::to_string(n++) + ".tif";
    test::run_ok("gdal_translate -q -srcwin " + std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(tw) + " " +
       std::to_string(th) + " " + tif + " " + t);
    tiles += " " + t;
  }
  test::run_ok("gdalbuildvrt -q " + vrt + tiles);
  for (const std::string kind : {"lws", "exr"}) {
    const std::string a = dir() + "/mosaic." + kind, b = dir() + "/vrt." + kind;
    ASSERT_EQ(run("build " + tif + " -o " + a + " --quiet").first, 0);
    const auto r = run("build " + vrt + " -o " + b + " --quiet");
    ASSERT_EQ(r.first, 0) << r.second;
    expect_same_store(a, b);
    // The VRT's geotransform, as gdalinfo gives it.
    const auto info = test::run_command("gdalinfo -json " + vrt);
    const nlohmann::json j = nlohmann::json::parse(info.second, nullptr, false);
    ASSERT_TRUE(j.is_object()) << info.second;
    const std::vector<double> t = j["geoTransform"].get<std::vector<double>>();
    const PartHeader hb = open_store(b)->header(0);
    EXPECT_EQ(std::vector<double>(hb.geo.transform.begin(), hb.geo.transform.end()), t);
    EXPECT_EQ(crs_name(hb.geo), "EPSG:32633 (WGS 84 / UTM zone 33N)");
    EXPECT_EQ(run("verify " + vrt + " " + b).first, 0);
  }
  // --band: a chosen subset, in order, and verify given the same.
  const std::string c = dir() + "/bands.lws";
  auto r = run("build " + vrt + " --band 3,1 -o " + c + " --quiet");
  ASSERT_EQ(r.first, 0) << r.second;
  EXPECT_EQ(open_store(c)->header(0).channels, (std::vector<std::string>{"B", "R"}));
  r = run("verify " + vrt + " " + c + " --band 3,1");
  EXPECT_EQ(r.first, 0) << r.second;
  r = run("build " + vrt + " --band 3,0 -o " + dir() + "/bad.lws --quiet");
  EXPECT_NE(r.first, 0);
  EXPECT_NE(r.second.find("--band wants"), std::string::npos) << r.second;
  r = run("build " + vrt + " --band 5 -o " + dir() + "/bad.lws --quiet");
  EXPECT_NE(r.first, 0);
  EXPECT_NE(r.second.find("scene.vrt: has no band 5"), std::string::npos) << r.second;
}

}  // namespace
}  // namespace lw
