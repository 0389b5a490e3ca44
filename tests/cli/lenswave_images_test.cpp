// The command line's image side: OpenImageIO loaded only where an image is
// read or written, one-line reasons for bad image inputs, GeoTIFF
// georeferencing carried through a store, and images of many channels.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/georef.h"
#include "io/image_io.h"
#include "store/part_header.h"
#include "tests/test_util.h"

namespace lw {
namespace {

std::pair<int, std::string> run(const std::string& args) {
  return test::run_command(std::string(LENSWAVE_BIN) + " " + args);
}

std::string dir() {
  static const std::string d = test::temp_dir("cli_images");
  return d;
}

Image noise(int w, int h, std::vector<std::string> ch, PixelType t, unsigned seed = 1) {
  Image img;
  img.width = w;
  img.height = h;
  img.channel_names = std::move(ch);
  img.pixel_type = t;
  img.planes.resize(static_cast<size_t>(w) * h * img.channels());
  const size_t top = static_cast<size_t>(pixel_type_max(t)) + 1;
  for (size_t i = 0; i < img.planes.size(); ++i) img.planes[i] = static_cast<float>((i * 7919 + seed * 31337) % top);
  return img;
}

std::string store(const std::string& name) {
  const std::string png = dir() + "/" + name + ".png", lws = dir() + "/" + name + ".lws";
  if (!std::filesystem::exists(lws)) {
    write_image(png, noise(300, 200, {"R", "G", "B"}, PixelType::kUInt8), PixelType::kUInt8);
    EXPECT_EQ(run("build " + png + " -o " + lws + " --quiet").first, 0);
  }
  return lws;
}

bool has_tool(const std::string& tool) { return test::run_command("command -v " + tool).first == 0; }

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

void expect_one_line(const std::pair<int, std::string>& r, const std::string& reason) {
  EXPECT_NE(r.first, 0) << r.second;
  EXPECT_EQ(lines(r.second), 1) << r.second;
  EXPECT_NE(r.second.find(reason), std::string::npos) << "want '" << reason << "' in: " << r.second;
  EXPECT_EQ(r.second.rfind("lenswave: ", 0), 0u) << r.second;
}

// --- start-up: store commands never load OpenImageIO ---

bool maps_oiio(const std::string& args) {
  // The dynamic loader lists every library it loads (dlopen included).
  const auto r = test::run_command("LD_DEBUG=files " + std::string(LENSWAVE_BIN) + " " + args);
  return r.second.find("libOpenImageIO.so") != std::string::npos;
}

TEST(CliImages, StoreCommandsDoNotLoadOpenImageIO) {
  const std::string s = store("startup");
  EXPECT_FALSE(maps_oiio("info " + s));
  EXPECT_FALSE(maps_oiio("info --json " + s));
  EXPECT_FALSE(maps_oiio("filters"));
  EXPECT_FALSE(maps_oiio("--help"));
  EXPECT_FALSE(maps_oiio("reconstruct " + s + " --level 1 -o " + dir() + "/l1.exr"));
  EXPECT_FALSE(maps_oiio("roi " + s + " --context-level 3 --at 1,1 --levels 2 -o " + dir() + "/w.exr"));
  EXPECT_FALSE(maps_oiio("bench store " + s + " --context-level 3 --levels 2 --windows 4"));
  // Nor does a build from a grey or RGB PNG (libpng, io/png_reader.h).
  EXPECT_FALSE(maps_oiio("build " + dir() + "/startup.png -o " + dir() + "/again.lws --quiet"));
  // The check sees OpenImageIO where it is used: PNG out, PNG with alpha in.
  EXPECT_TRUE(maps_oiio("reconstruct " + s + " -o " + dir() + "/back.png"));
  write_image(dir() + "/startup_rgba.png", noise(40, 30, {"R", "G", "B", "A"}, PixelType::kUInt8), PixelType::kUInt8);
  EXPECT_TRUE(maps_oiio("build " + dir() + "/startup_rgba.png -o " + dir() + "/rgba.lws --quiet"));
}

TEST(CliImages, MissingModuleIsOneLineAndStoresStillWork) {
  const std::string s = store("nomodule");
  const std::string env = "LENSWAVE_OIIO_MODULE=" + dir() + "/no_such_module.so ";
  const auto r = test::run_command(env + LENSWAVE_BIN + " reconstruct " + s + " -o " + dir() + "/nm.png");
  expect_one_line(r, "needs this module (OpenImageIO)");
  EXPECT_FALSE(std::filesystem::exists(dir() + "/nm.png"));
  EXPECT_EQ(test::run_command(env + LENSWAVE_BIN + " info " + s).first, 0);
  EXPECT_EQ(test::run_command(env + LENSWAVE_BIN + " reconstruct " + s + " -o " + dir() + "/nm.exr").first, 0);
}

TEST(CliImages, ExrOutputsKeepValues) {
  // Written with OpenEXR directly now: float levels exact, integer level 0
  // as half scaled to 0..1 (OpenImageIO's convention, as before).
  const std::string s = store("exr");
  ASSERT_EQ(run("reconstruct " + s + " --level 2 -o " + dir() + "/e2.exr").first, 0);
  ASSERT_EQ(run("reconstruct " + s + " --level 2 -o " + dir() + "/e2.tif").first, 0);
  EXPECT_EQ(read_image(dir() + "/e2.exr").planes, read_image(dir() + "/e2.tif").planes);
  ASSERT_EQ(run("reconstruct " + s + " -o " + dir() + "/e0.exr").first, 0);
  const Image e0 = read_image(dir() + "/e0.exr"), png = read_image(dir() + "/exr.png");
  EXPECT_EQ(e0.channel_names, png.channel_names);
  ASSERT_EQ(e0.planes.size(), png.planes.size());
  for (size_t i = 0; i < png.planes.size(); i += 97) EXPECT_NEAR(e0.planes[i] * 255.0, png.planes[i], 0.07) << i;
}

// --- bad image inputs: one line with the reason (issue 11, defect 4) ---

TEST(CliImages, BadInputsGiveTheReason) {
  const std::string zero = dir() + "/zero.png", junk = dir() + "/junk.png", cut = dir() + "/cut.png";
  std::ofstream(zero).close();
  std::ofstream(junk) << "this is not an image at all, just text";
  write_image(dir() + "/whole.png", noise(64, 64, {"Y"}, PixelType::kUInt8), PixelType::kUInt8);
  {
    std::ifstream in(dir() + "/whole.png", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  const std::string s = store("bad");
  const std::string out = dir() + "/bad_out.lws";
  for (const std::string& cmd : {std::string("build %s -o ") + out, std::string("contours %s --iso 100 -o ") + dir() + "/c.txt",
                                 std::string("verify %s ") + s}) {
    const auto with_env = [&](const std::string& env, const std::string& f) {
      std::string c = cmd;
      c.replace(c.find("%s"), 2, f);
      return test::run_command(env + " " + std::string(LENSWAVE_BIN) + " " + c);
    };
    const auto with = [&](const std::string& f) { return with_env("", f); };
    expect_one_line(with(dir() + "/missing.png"), "missing.png: no such file");
    expect_one_line(with(zero), "zero.png: empty file (0 bytes)");
    expect_one_line(with(junk), "junk.png: not an image OpenImageIO can read: ");
    // libpng's own lines stay out of it. Leak checks off for this one run:
    // libpng's error longjmp skips a std::string inside OpenImageIO's PNG
    // reader (31 bytes, in the library, not ours), which LeakSanitizer
    // would report in the sanitizer build.
    const auto r = with_env("ASAN_OPTIONS=detect_leaks=0", cut);
    expect_one_line(r, "cut.png: ");
    EXPECT_NE(r.second.find("truncated or corrupt"), std::string::npos) << r.second;
    EXPECT_EQ(r.second.find("libpng error"), std::string::npos) << r.second;
    EXPECT_EQ(r.second.find("libpng warning"), std::string::npos) << r.second;
  }
  // A cut RGBA PNG goes to OpenImageIO (io/png_reader.h leaves alpha to
  // it) and libpng is still quiet there: it is not linked into the program,
  // whose global scope would put it ahead of the OIIO module's wrappers.
  {
    const std::string rgba = dir() + "/rgba.png", cut_rgba = dir() + "/cut_rgba.png";
    write_image(rgba, noise(64, 64, {"R", "G", "B", "A"}, PixelType::kUInt8), PixelType::kUInt8);
    std::ifstream in(rgba, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::ofstream(cut_rgba, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    const auto r = test::run_command("ASAN_OPTIONS=detect_leaks=0 " + std::string(LENSWAVE_BIN) + " build " + cut_rgba +
                                     " -o " + out);
    expect_one_line(r, "cut_rgba.png: ");
    EXPECT_EQ(r.second.find("libpng error"), std::string::npos) << r.second;
    EXPECT_EQ(r.second.find("libpng warning"), std::string::npos) << r.second;
  }
  EXPECT_FALSE(std::filesystem::exists(out));
  if (geteuid() != 0) {  // root reads everything
    const std::string locked = dir() + "/locked.png";
    std::filesystem::copy_file(dir() + "/whole.png", locked, std::filesystem::copy_options::overwrite_existing);
    chmod(locked.c_str(), 0);
    expect_one_line(run("build " + locked + " -o " + out), "locked.png: cannot read: Permission denied");
  }
}

// A little-endian baseline TIFF: 8-bit gray, one strip of `data` bytes,
// declaring w x h pixels.
void write_tiff(const std::string& path, uint32_t w, uint32_t h, const std::string& data) {
  std::string b = "II*";
  b += '\0';
  const auto u16 = [&](uint32_t v) { b += char(v & 255); b += char(v >> 8 & 255); };
  const auto u32 = [&](uint32_t v) { u16(v & 0xffff); u16(v >> 16); };
  const int entries = 9;
  const uint32_t ifd = 8, data_at = ifd + 2 + entries * 12 + 4;
  u32(ifd);
  u16(entries);
  const auto tag = [&](uint16_t t, uint16_t type, uint32_t value) {
    u16(t); u16(type); u32(1);
    if (type == 3) { u16(value); u16(0); } else u32(value);
  };
  tag(256, 4, w);                // ImageWidth
  tag(257, 4, h);                // ImageLength
  tag(258, 3, 8);                // BitsPerSample
  tag(259, 3, 1);                // Compression: none
  tag(262, 3, 1);                // Photometric: black is zero
  tag(273, 4, data_at);          // StripOffsets
  tag(277, 3, 1);                // SamplesPerPixel
  tag(278, 4, h);                // RowsPerStrip
  tag(279, 4, static_cast<uint32_t>(data.size()));  // StripByteCounts
  u32(0);
  b += data;
  std::ofstream(path, std::ios::binary) << b;
}

TEST(CliImages, TinyFileDeclaringAHugeImageIsRefusedAtOnce) {
  const std::string huge = dir() + "/huge.tif", out = dir() + "/huge_out.lws";
  write_tiff(huge, 100000, 100000, std::string(16, '\x7f'));
  for (const std::string& cmd : {"build " + huge + " -o " + out, "verify " + huge + " " + store("huge"),
                                 "contours " + huge + " --iso 1 -o " + dir() + "/h.txt"})
    expect_one_line(run(cmd), "huge.tif: declares 1e+10 bytes of pixels but the file holds 138 bytes");
  EXPECT_FALSE(std::filesystem::exists(out));
  for (auto& e : std::filesystem::directory_iterator(dir()))
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
  // The same header with its 16 bytes honest (4x4) builds.
  write_tiff(huge, 4, 4, std::string(16, '\x7f'));
  EXPECT_EQ(run("build " + huge + " -o " + out + " --levels 1 --quiet").first, 0);
  // A file whose strip is shorter than it declares, within the ratio,
  // fails when its rows are read, in one line.
  write_tiff(huge, 300, 300, std::string(16, '\x7f'));
  expect_one_line(run("build " + huge + " -o " + dir() + "/short.lws"), "huge.tif: ");
  // Generous for real compression: a constant 2048x2048 PNG (deflate, ~1000:1) builds.
  Image flat = noise(2048, 2048, {"Y"}, PixelType::kUInt8);
  std::fill(flat.planes.begin(), flat.planes.end(), 7.f);
  write_image(dir() + "/flat.png", flat, PixelType::kUInt8);
  EXPECT_EQ(run("build " + dir() + "/flat.png -o " + dir() + "/flat.lws --quiet").first, 0);
}

// --- more than four channels (multispectral) ---

TEST(CliImages, SixChannelsSurviveBuildRoiAndReconstruct) {
  const std::vector<std::string> bands = {"B1", "B2", "B3", "B4", "B5", "B6"};
  const Image img = noise(96, 80, bands, PixelType::kUInt16, 5);
  const std::string tif = dir() + "/six.tif";
  write_image(tif, img, PixelType::kUInt16);
  for (const std::string ext : {"lws", "exr"}) {
    const std::string s = dir() + "/six." + ext;
    auto r = run("build " + tif + " -o " + s + " --quiet");
    ASSERT_EQ(r.first, 0) << r.second;
    r = run("reconstruct " + s + " -o " + dir() + "/six_back.tif");
    ASSERT_EQ(r.first, 0) << r.second;
    const Image back = read_image(dir() + "/six_back.tif");
    EXPECT_EQ(back.channel_names, read_image(tif).channel_names) << ext;  // TIFF names no bands
    EXPECT_EQ(back.pixel_type, PixelType::kUInt16);
    EXPECT_EQ(back.planes, img.planes) << ext;
    // A window at full resolution is the crop of the image, every band
    // (float32 .tif: exact from the integer transform, within float
    // rounding from the float one).
    const double tolerance = ext == std::string("lws") ? 0 : 0.02;
    r = run("roi " + s + " --context-level 2 --at 3,2 --size 8 --levels 2 -o " + dir() + "/six_w.tif");
    ASSERT_EQ(r.first, 0) << r.second;
    const Image w = read_image(dir() + "/six_w.tif");
    ASSERT_EQ(w.channels(), 6);
    ASSERT_EQ(w.width, 32);
    bool same = true;
    for (int c = 0; c < 6; ++c)
      for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x)
          same &= std::fabs(w.plane(c)[y * 32 + x] - img.plane(c)[(8 + y) * 96 + 12 + x]) <= tolerance;
    EXPECT_TRUE(same) << ext;
  }
  // EXR names its bands; the store keeps the names.
  write_image(dir() + "/six_in.exr", img, PixelType::kFloat);
  ASSERT_EQ(run("build " + dir() + "/six_in.exr -o " + dir() + "/six_named.lws --quiet").first, 0);
  const auto r = run("info --json " + dir() + "/six_named.lws");
  EXPECT_NE(r.second.find("\"channels\": [\"B1\", \"B2\", \"B3\", \"B4\", \"B5\", \"B6\"]"), std::string::npos) << r.second;
}

// --- georeferencing (issue 13 item 3) ---

// gdalinfo -json's geoTransform of `path`.
std::vector<double> geotransform(const std::string& path, std::string* json = nullptr) {
  const auto r = test::run_command("gdalinfo -json " + path);
  if (json) *json = r.second;
  const size_t at = r.second.find("\"geoTransform\"");
  std::vector<double> t;
  if (at == std::string::npos) return t;
  std::istringstream in(r.second.substr(r.second.find('[', at) + 1));
  for (int i = 0; i < 6; ++i) {
    double v;
    char sep;
    in >> v >> sep;
    t.push_back(v);
  }
  return t;
}

TEST(CliImages, GeoTiffKeepsItsPlaceThroughTheStore) {
  if (!has_tool("gdal_translate") || !has_tool("gdalinfo")) GTEST_SKIP() << "needs gdal-bin";
  const std::string png = dir() + "/map.png", geo = dir() + "/map.tif";
  write_image(png, noise(200, 120, {"Y"}, PixelType::kUInt8, 9), PixelType::kUInt8);
  // 10 m pixels in UTM 33N, upper-left corner (500000, 4650000).
  auto r = test::run_command("gdal_translate -q -of GTiff -a_srs EPSG:32633 -a_ullr 500000 4650000 502000 4648800 " +
                             png + " " + geo);
  ASSERT_EQ(r.first, 0) << r.second;
  for (const std::string kind : {"lws", "exr"}) {
    const std::string s = dir() + "/map." + kind;
    r = run("build " + geo + " -o " + s + " --quiet" + (kind == "exr" ? " --filter bior2.2" : ""));
    ASSERT_EQ(r.first, 0) << r.second;
    r = run("info --json " + s);
    EXPECT_NE(r.second.find("\"georef\": {\"transform\": [500000, 10, 0, 4650000, 0, -10]"), std::string::npos) << r.second;
    EXPECT_NE(r.second.find("\"ProjectedCSTypeGeoKey\": 32633"), std::string::npos) << r.second;
    EXPECT_NE(run("info " + s).second.find("georef       origin 500000, 4650000, pixel 10 x -10"), std::string::npos);

    // Level 0 is the input's own grid.
    ASSERT_EQ(run("reconstruct " + s + " -o " + dir() + "/l0.tif").first, 0);
    std::string json;
    EXPECT_EQ(geotransform(dir() + "/l0.tif", &json), (std::vector<double>{500000, 10, 0, 4650000, 0, -10}));
    EXPECT_NE(json.find("UTM zone 33N"), std::string::npos) << json;
    EXPECT_NE(json.find("\"size\":[\n    200,\n    120\n  ]"), std::string::npos) << json;

    // Level 2: 40 m pixels, shifted by the filter's phase (level_sampling,
    // which tests/common/georef_test.cpp checks against the transform itself).
    PartHeader h;
    h.filter = "bior2.2";
    const LevelSampling s2 = level_sampling(h, 2), s1 = level_sampling(h, 1);
    ASSERT_EQ(run("reconstruct " + s + " --level 2 -o " + dir() + "/l2.tif").first, 0);
    EXPECT_EQ(geotransform(dir() + "/l2.tif", &json),
              (std::vector<double>{500000 + 10 * s2.offset_x, 40, 0, 4650000 - 10 * s2.offset_y, 0, -40}));
    EXPECT_NE(json.find("UTM zone 33N"), std::string::npos) << json;
    EXPECT_NE(json.find("\"size\":[\n    50,\n    30\n  ]"), std::string::npos) << json;

    // A window: context level 2, corner (2, 1), 1 level up -> level 1,
    // top-left level-1 sample (4, 2), 16x16.
    r = run("roi " + s + " --context-level 2 --at 2,1 --size 8 --levels 1 -o " + dir() + "/w.tif");
    ASSERT_EQ(r.first, 0) << r.second;
    EXPECT_EQ(geotransform(dir() + "/w.tif", &json),
              (std::vector<double>{500000 + 10 * (s1.offset_x + 8), 20, 0, 4650000 - 10 * (s1.offset_y + 4), 0, -20}));
    EXPECT_NE(json.find("\"size\":[\n    16,\n    16\n  ]"), std::string::npos) << json;
    EXPECT_NE(json.find("UTM zone 33N"), std::string::npos) << json;
    // Not a GeoTIFF format: nothing to write, and no error.
    EXPECT_EQ(run("roi " + s + " --context-level 2 --at 2,1 --size 8 --levels 1 -o " + dir() + "/w.exr").first, 0);
  }
}

// The matrix form of GeoTIFF georeferencing (ModelTransformationTag, which
// GDAL writes for a rotated or sheared grid): read into the store, written
// back at level 0, and moved with the level's sampling at level 2.
TEST(CliImages, GeoTiffMatrixFormKeepsItsPlace) {
  if (!has_tool("gdal_translate") || !has_tool("gdalinfo")) GTEST_SKIP() << "needs gdal-bin";
  const std::string png = dir() + "/sheared.png", vrt = dir() + "/sheared.vrt", geo = dir() + "/sheared.tif";
  write_image(png, noise(200, 120, {"Y"}, PixelType::kUInt8, 11), PixelType::kUInt8);
  const std::vector<double> t = {500000, 10, 2, 4650000, 1, -10};
  std::ofstream(vrt) << "<VRTDataset rasterXSize=\"200\" rasterYSize=\"120\"><SRS>EPSG:32633</SRS>"
                        "<GeoTransform>500000, 10, 2, 4650000, 1, -10</GeoTransform>"
                        "<VRTRasterBand dataType=\"Byte\" band=\"1\"><SimpleSource><SourceFilename relativeToVRT=\"0\">"
                     << png << "</SourceFilename><SourceBand>1</SourceBand></SimpleSource></VRTRasterBand></VRTDataset>\n";
  auto r = test::run_command("gdal_translate -q -of GTiff " + vrt + " " + geo);
  ASSERT_EQ(r.first, 0) << r.second;
  ASSERT_EQ(geotransform(geo), t);  // the input itself holds the matrix form
  const std::string s = dir() + "/sheared.lws";
  r = run("build " + geo + " -o " + s + " --quiet --filter bior2.2");
  ASSERT_EQ(r.first, 0) << r.second;
  r = run("info --json " + s);
  EXPECT_NE(r.second.find("\"georef\": {\"transform\": [500000, 10, 2, 4650000, 1, -10]"), std::string::npos) << r.second;
  ASSERT_EQ(run("reconstruct " + s + " -o " + dir() + "/sheared_l0.tif").first, 0);
  EXPECT_EQ(geotransform(dir() + "/sheared_l0.tif"), t);
  PartHeader h;
  h.filter = "bior2.2";
  const LevelSampling s2 = level_sampling(h, 2);
  ASSERT_EQ(run("reconstruct " + s + " --level 2 -o " + dir() + "/sheared_l2.tif").first, 0);
  EXPECT_EQ(geotransform(dir() + "/sheared_l2.tif"),
            (std::vector<double>{t[0] + t[1] * s2.offset_x + t[2] * s2.offset_y, t[1] * 4, t[2] * 4,
                                 t[3] + t[4] * s2.offset_x + t[5] * s2.offset_y, t[4] * 4, t[5] * 4}));
}

}  // namespace
}  // namespace lw
