// OME-Zarr export: read back by Debian's python3-zarr (read_ome_zarr.py),
// every scale equal to reconstruct --level K of every slice, the metadata
// OME-Zarr 0.4 asks for, and the output folder all or nothing.
#include "pipeline/export_zarr.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/io_error.h"
#include "pipeline/export_options.h"
#include "pipeline/reconstruct.h"
#include "pipeline/store_build.h"
#include "tests/io/io_test_util.h"

namespace lw {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string build(const std::string& dir, const std::string& name, int slices, int w, int h, PixelType t,
                  int channels, const std::string& filter, int levels, std::array<float, 3> spacing = {0, 0, 0}) {
  const std::string stack = dir + "/" + name + "_in";
  fs::create_directories(stack);
  const std::vector<std::string> ch = channels == 1 ? std::vector<std::string>{"Y"} : std::vector<std::string>{"R", "G", "B"};
  for (int z = 0; z < slices; ++z)
    write_image(stack + "/s" + std::to_string(z) + ".png", test::noise_image(w, h, ch, t, 7 + z), t);
  StoreBuildOptions o;
  o.build.filter = filter;
  o.build.levels = levels;
  o.spacing = spacing;
  const std::string out = dir + "/" + name;
  build_store(*open_slices({stack}), out, o);
  return out;
}

json read_json(const fs::path& p) {
  std::ifstream f(p);
  return json::parse(f);
}

// What read_ome_zarr.py compares against: each level of each exported
// slice as reconstruct_level gives it, in the array's (c, z, y, x) order,
// level 0 rounded and clamped to the input's type as write_image does.
void write_expected(const StoreReader& store, const std::vector<int>& parts, const std::string& dir,
                    const json& zattrs) {
  fs::create_directories(dir);
  const PartHeader& h = store.header(parts.front());
  const bool has_c = h.channels.size() > 1, has_z = parts.size() > 1;
  json manifest;
  if (has_c) manifest["axes"].push_back("c");
  if (has_z) manifest["axes"].push_back("z");
  manifest["axes"].push_back("y");
  manifest["axes"].push_back("x");
  for (int k = 0; k <= h.levels; ++k) {
    std::vector<std::vector<float>> planes;  // [c][z] -> h x w
    int w = 0, hh = 0;
    for (size_t c = 0; c < h.channels.size(); ++c)
      for (int part : parts) {
        const Image img = reconstruct_level(store, part, k);
        w = img.width, hh = img.height;
        std::vector<float> p(img.plane(static_cast<int>(c)), img.plane(static_cast<int>(c)) + static_cast<size_t>(w) * hh);
        if (k == 0 && is_integer(h.pixel_type))
          for (float& v : p)
            v = static_cast<float>(std::clamp(std::nearbyint(static_cast<double>(v)), pixel_type_min(h.pixel_type),
                                              pixel_type_max(h.pixel_type)));
        planes.push_back(std::move(p));
      }
    std::ofstream f(dir + "/" + std::to_string(k) + ".f32", std::ios::binary);
    for (const auto& p : planes) f.write(reinterpret_cast<const char*>(p.data()), static_cast<std::streamsize>(p.size() * 4));
    json level;
    level["dtype"] = k > 0 ? "<f4" : h.pixel_type == PixelType::kUInt8 ? "|u1" : h.pixel_type == PixelType::kUInt16 ? "<u2" : "<f4";
    if (has_c) level["shape"].push_back(h.channels.size());
    if (has_z) level["shape"].push_back(parts.size());
    level["shape"].push_back(hh);
    level["shape"].push_back(w);
    // The transforms are checked in C++ below; the script checks the file
    // says what this header says.
    for (const json& t : zattrs["multiscales"][0]["datasets"][k]["coordinateTransformations"])
      level[t["type"].get<std::string>()] = t[t["type"].get<std::string>()];
    if (!level.contains("translation")) level["translation"] = std::vector<double>(level["scale"].size(), 0.0);
    manifest["levels"].push_back(level);
  }
  std::ofstream(dir + "/manifest.json") << manifest.dump();
}

void expect_python_reads_it_back(const std::string& zarr, const std::string& expected) {
  const std::string script = std::string(LENSWAVE_SOURCE_DIR) + "/tests/pipeline/read_ome_zarr.py";
  const auto [code, out] = test::run_command("/usr/bin/python3 " + script + " " + zarr + " " + expected);
  EXPECT_EQ(code, 0) << out;
}

// An RGB 8-bit stack (integer transform, .lws): c, z, y and x, several
// chunks with partial edge chunks at every level, each scale equal to
// reconstruct --level K of each slice; haar's level-K sample is the mean
// of a 2^K block, centred at (2^K - 1) / 2.
TEST(ExportZarr, StackReadsBackAsEveryLevelOfEverySlice) {
  const std::string dir = test::temp_dir("export_zarr");
  const std::string store_path = build(dir, "rgb.lws", 3, 300, 270, PixelType::kUInt8, 3, "haar", 3, {0.5f, 0.25f, 2.f});
  const auto store = open_store(store_path);
  const std::string out = dir + "/rgb.zarr";
  std::vector<double> progress;
  ExportOptions o;
  o.progress = [&](double f) { progress.push_back(f); };
  export_ome_zarr(*store, out, o);

  EXPECT_EQ(read_json(fs::path(out) / ".zgroup"), json({{"zarr_format", 2}}));
  const json zattrs = read_json(fs::path(out) / ".zattrs");
  const json& ms = zattrs["multiscales"][0];
  EXPECT_EQ(ms["version"], "0.4");
  EXPECT_EQ(ms["axes"], json::parse(R"([{"name":"c","type":"channel"},{"name":"z","type":"space"},
                                        {"name":"y","type":"space"},{"name":"x","type":"space"}])"));
  ASSERT_EQ(ms["datasets"].size(), 4u);
  for (int k = 0; k <= 3; ++k) {
    const json& t = ms["datasets"][k]["coordinateTransformations"];
    EXPECT_EQ(ms["datasets"][k]["path"], std::to_string(k));
    EXPECT_EQ(t[0]["scale"], json({1.0, 2.0, 0.25 * (1 << k), 0.5 * (1 << k)})) << k;
    const double centre = ((1 << k) - 1) / 2.0;
    if (k > 0) EXPECT_EQ(t[1]["translation"], json({0.0, 0.0, centre * 0.25, centre * 0.5})) << k;
    else EXPECT_EQ(t.size(), 1u);
    const json zarray = read_json(fs::path(out) / std::to_string(k) / ".zarray");
    EXPECT_EQ(zarray["chunks"], json({1, 1, 256, 256}));
    EXPECT_EQ(zarray["dimension_separator"], "/");
    EXPECT_EQ(zarray["compressor"]["id"], "zlib");
    EXPECT_EQ(zarray["dtype"], k == 0 ? "|u1" : "<f4");
  }
  EXPECT_TRUE(fs::exists(fs::path(out) / "0/2/1/1/1"));  // channel 2, slice 1, chunk (1, 1): the edge chunk
  ASSERT_FALSE(progress.empty());
  EXPECT_DOUBLE_EQ(progress.back(), 1.0);
  EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));

  write_expected(*store, {0, 1, 2}, dir + "/rgb_expected", zattrs);
  expect_python_reads_it_back(out, dir + "/rgb_expected");
  EXPECT_FALSE(test::has_temporaries(dir));
}

// A gray 16-bit image in a float OpenEXR store with an odd-length filter:
// y and x only, level 0 as <u2, the translation the filter's phase
// (level_sampling), one slice chosen from a stack.
TEST(ExportZarr, GrayFloatStoreAndOneSlice) {
  const std::string dir = test::temp_dir("export_zarr_gray");
  const std::string store_path = build(dir, "gray.exr", 2, 200, 136, PixelType::kUInt16, 1, "bior2.2", 3);
  const auto store = open_store(store_path);
  const std::string out = dir + "/gray.zarr";
  ExportOptions o;
  o.slice = 1;
  export_ome_zarr(*store, out, o);
  const json zattrs = read_json(fs::path(out) / ".zattrs");
  const json& ms = zattrs["multiscales"][0];
  EXPECT_EQ(ms["axes"].size(), 2u);
  for (int k = 1; k <= 3; ++k) {
    const LevelSampling s = level_sampling(store->header(1), k);
    const double t = s.offset_x + 0.5 * s.scale_x - 0.5;  // sample 0's centre, level-0 centre convention
    EXPECT_NE(t, ((1 << k) - 1) / 2.0) << k;  // bior2.2's phase is not haar's
    EXPECT_EQ(ms["datasets"][k]["coordinateTransformations"][1]["translation"], json({t, t})) << k;
  }
  EXPECT_EQ(read_json(fs::path(out) / "0" / ".zarray")["dtype"], "<u2");
  write_expected(*store, {part_of_slice(*store, 1)}, dir + "/gray_expected", zattrs);
  expect_python_reads_it_back(out, dir + "/gray_expected");
}

// All or nothing: a file in the way is refused and left alone; a previous
// export is replaced whole; a failed export leaves no folder.
TEST(ExportZarr, OutputIsReplacedWholeOrNotAtAll) {
  const std::string dir = test::temp_dir("export_zarr_atomic");
  const std::string store_path = build(dir, "a.lws", 1, 64, 48, PixelType::kUInt8, 1, "haar", 2);
  const auto store = open_store(store_path);
  const std::string file = dir + "/taken.zarr";
  std::ofstream(file) << "not a folder";
  EXPECT_THROW(export_ome_zarr(*store, file, {}), IoError);
  EXPECT_EQ(fs::file_size(file), 12u);

  const std::string out = dir + "/a.zarr";
  export_ome_zarr(*store, out, {});
  std::ofstream(fs::path(out) / "stale") << "x";
  export_ome_zarr(*store, out + "/", {});  // the folder's name with a slash is the same folder
  EXPECT_FALSE(fs::exists(fs::path(out) / "stale"));
  EXPECT_TRUE(fs::exists(fs::path(out) / "2" / ".zarray"));

  ExportOptions bad;
  bad.slice = 5;
  EXPECT_THROW(export_ome_zarr(*store, dir + "/none.zarr", bad), IoError);
  EXPECT_FALSE(fs::exists(dir + "/none.zarr"));
  for (auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
}

}  // namespace
}  // namespace lw
