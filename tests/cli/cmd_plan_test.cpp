// `lenswave plan`, `build-task` and `merge PLAN` as an engine runs them:
// each task from another folder, then the merge; the store reconstructs the
// input exactly and matches `build` (verify), and a task run before its
// inputs exits non-zero with one line naming them.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "tests/test_util.h"

namespace lw {
namespace {

std::pair<int, std::string> run(const std::string& args) { return test::run_command(std::string(LENSWAVE_BIN) + " " + args); }

TEST(PlanCommands, PlanTasksMergeFromAnotherFolder) {
  const std::string d = test::temp_dir("cli_plan");
  std::mt19937 rng(1);
  {
    std::ofstream f(d + "/in.raw", std::ios::binary);  // raw: no OpenImageIO to load in every task
    for (int i = 0; i < 320 * 256; ++i) f.put(static_cast<char>(rng() % 256));
  }
  auto r = test::run_command("cd " + d + " && " + LENSWAVE_BIN + " plan in.raw --raw 320x256x1:uint8 -o out.lws --tasks 3 --tile-size 16 --min-task-samples 0");
  ASSERT_EQ(r.first, 0) << r.second;
  std::ifstream in(d + "/out.lws.plan.json");
  const nlohmann::json plan = nlohmann::json::parse(in);
  ASSERT_GT(plan.at("tasks").size(), 2u);
  EXPECT_EQ(plan.at("version"), 1);
  // The last task needs others: run first, it names what is missing.
  const int last = static_cast<int>(plan.at("tasks").size()) - 1;
  r = run("build-task " + d + "/out.lws.plan.json " + std::to_string(last));
  EXPECT_NE(r.first, 0);
  EXPECT_EQ(std::count(r.second.begin(), r.second.end(), '\n'), 1) << r.second;
  EXPECT_NE(r.second.find("is not done yet"), std::string::npos) << r.second;
  for (int i = 0; i <= last; ++i) {  // from / : the plan's workdir is what counts
    r = test::run_command(std::string("cd / && ") + LENSWAVE_BIN + " build-task " + d + "/out.lws.plan.json " +
                          std::to_string(i));
    ASSERT_EQ(r.first, 0) << r.second;
  }
  r = run("merge " + d + "/out.lws.plan.json");
  ASSERT_EQ(r.first, 0) << r.second;
  r = test::run_command("cd " + d + " && " + LENSWAVE_BIN + " verify in.raw out.lws --raw 320x256x1:uint8");
  EXPECT_EQ(r.first, 0) << r.second;
  r = test::run_command("cd " + d + " && " + LENSWAVE_BIN + " build in.raw --raw 320x256x1:uint8 -o one.lws --tile-size 16 -q && " +
                        LENSWAVE_BIN + " info --json one.lws | sed 's/\"one.lws\"//' > one.json && " + LENSWAVE_BIN +
                        " info --json out.lws | sed 's/\"out.lws\"//' > out.json && cmp one.json out.json");
  EXPECT_EQ(r.first, 0) << r.second;
}

// An OpenEXR store from band tasks, as an engine runs them: the merged
// file is the one `build` writes, byte for byte (SHA-256), with every option
// the plan carries (here zips compression, the haar filter, 3 levels).
TEST(PlanCommands, ExrBandsMergeToTheBuildsFile) {
  const std::string d = test::temp_dir("cli_plan_exr");
  std::mt19937 rng(3);
  {
    std::ofstream f(d + "/in.raw", std::ios::binary);
    for (int i = 0; i < 384 * 320; ++i) f.put(static_cast<char>(rng() % 256));
  }
  const std::string cd = "cd " + d + " && " + LENSWAVE_BIN;
  const std::string opts = " --raw 384x320x1:uint8 --tile-size 16 --compression zips --filter haar --levels 3";
  auto r = test::run_command(cd + " plan in.raw -o out.exr --tasks 4 --min-task-samples 0" + opts);
  ASSERT_EQ(r.first, 0) << r.second;
  std::ifstream in(d + "/out.exr.plan.json");
  const nlohmann::json plan = nlohmann::json::parse(in);
  ASSERT_GT(plan.at("tasks").size(), 2u);
  EXPECT_EQ(plan.at("tasks").at(0).at("kind"), "band");
  for (size_t i = 0; i < plan.at("tasks").size(); ++i) {
    r = test::run_command(cd + " build-task out.exr.plan.json " + std::to_string(i));
    ASSERT_EQ(r.first, 0) << r.second;
  }
  r = test::run_command(cd + " merge out.exr.plan.json && " + LENSWAVE_BIN + " build in.raw -o one.exr -q" + opts +
                        " && sha256sum < one.exr > one.sha && sha256sum < out.exr > out.sha && cmp one.sha out.sha");
  EXPECT_EQ(r.first, 0) << r.second;
}

// A band task reads its rows of a tiled BigTIFF: whole tile rows from the
// first one its halo touches (not from the top).
TEST(PlanCommands, TiledBigTiffBands) {
  const std::string d = test::temp_dir("cli_plan_tiff");
  std::mt19937 rng(2);
  {
    std::ofstream f(d + "/in.pgm", std::ios::binary);
    f << "P5 256 256 255\n";
    for (int i = 0; i < 256 * 256; ++i) f.put(static_cast<char>(rng() % 256));
  }
  auto r = test::run_command("cd " + d + " && gdal_translate -q -co TILED=YES -co BLOCKXSIZE=48 -co BLOCKYSIZE=48 " +
                             "-co BIGTIFF=YES in.pgm in.tif");
  ASSERT_EQ(r.first, 0) << "gdal_translate (gdal-bin, tools/install_deps.sh) is needed: " << r.second;
  const std::string cd = "cd " + d + " && " + LENSWAVE_BIN;
  r = test::run_command(cd + " plan in.tif -o out.lws --tasks 3 --tile-size 16 --min-task-samples 0");
  ASSERT_EQ(r.first, 0) << r.second;
  std::ifstream in(d + "/out.lws.plan.json");
  const nlohmann::json plan = nlohmann::json::parse(in);
  for (size_t i = 0; i < plan.at("tasks").size(); ++i) {
    r = test::run_command(cd + " build-task out.lws.plan.json " + std::to_string(i));
    ASSERT_EQ(r.first, 0) << r.second;
  }
  r = test::run_command(cd + " merge out.lws.plan.json && " + LENSWAVE_BIN + " verify in.tif out.lws");
  EXPECT_EQ(r.first, 0) << r.second;
}

// A wide tiled TIFF splits into column blocks ("cols", "read_cols" in the
// plan), each task reading only the tiles its block and halo touch; the
// merged store is the file `build` writes (SHA-256), in both formats, and
// a task run before the blocks it needs exits non-zero with one line.
TEST(PlanCommands, ColumnBlocksOfAWideTiledTiff) {
  const std::string d = test::temp_dir("cli_plan_blocks");
  std::mt19937 rng(5);
  {
    std::ofstream f(d + "/in.pgm", std::ios::binary);
    f << "P5 2040 254 255\n";
    for (int i = 0; i < 2040 * 254; ++i) f.put(static_cast<char>(rng() % 256));
  }
  auto r = test::run_command("cd " + d + " && gdal_translate -q -co TILED=YES -co BLOCKXSIZE=64 -co BLOCKYSIZE=64 " +
                             "in.pgm in.tif");
  ASSERT_EQ(r.first, 0) << "gdal_translate (gdal-bin, tools/install_deps.sh) is needed: " << r.second;
  const std::string cd = "cd " + d + " && " + LENSWAVE_BIN;
  for (const std::string ext : {"lws", "exr"}) {
    const std::string opts = " --tile-size 16 --levels 4 --filter bior2.2";
    r = test::run_command(cd + " plan in.tif -o out." + ext + " --tasks 8 --min-task-samples 0" + opts);
    ASSERT_EQ(r.first, 0) << r.second;
    std::ifstream in(d + "/out." + ext + ".plan.json");
    const nlohmann::json plan = nlohmann::json::parse(in);
    const auto& tasks = plan.at("tasks");
    ASSERT_GT(tasks.size(), 2u);
    int blocks = 0;
    for (const auto& t : tasks) blocks += t.contains("cols") && t.contains("read_cols");
    EXPECT_GE(blocks, 8) << "no column blocks in " << plan.dump();
    const int last = static_cast<int>(tasks.size()) - 1;
    r = test::run_command(cd + " build-task out." + ext + ".plan.json " + std::to_string(last));
    EXPECT_NE(r.first, 0);
    EXPECT_EQ(std::count(r.second.begin(), r.second.end(), '\n'), 1) << r.second;
    EXPECT_NE(r.second.find("is not done yet"), std::string::npos) << r.second;
    for (int i = 0; i <= last; ++i) {
      r = test::run_command(cd + " build-task out." + ext + ".plan.json " + std::to_string(i));
      ASSERT_EQ(r.first, 0) << r.second;
    }
    r = test::run_command(cd + " merge out." + ext + ".plan.json && " + LENSWAVE_BIN + " build in.tif -o one." + ext +
                          " -q" + opts + " && sha256sum < one." + ext + " > one.sha && sha256sum < out." + ext +
                          " > out.sha && cmp one.sha out.sha");
    EXPECT_EQ(r.first, 0) << ext << ": " << r.second;
  }
}

}  // namespace
}  // namespace lw
