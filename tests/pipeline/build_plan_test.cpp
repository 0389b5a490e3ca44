// Distributed builds (pipeline/build_plan.h, build_task.h, merge_plan in
// store_merge.h): plan, run every task, merge, and compare with the
// one-machine build_store of the same input: the same headers, the same
// decoded coefficients in every tile, the same coded bytes of every tile,
// and (once commits lay tiles out by content, the format3 branch) the
// same file; over random sizes, tile sizes, filters, transforms, depths,
// channel counts and task counts, for images and volumes, and after tasks
// killed midway and run again; for compact and OpenEXR stores (every
// OpenEXR compression: the merged file is build's, byte for byte); plans
// that split columns (blocks) too, asserted to split them.
#include "pipeline/build_plan.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>

#include "common/io_error.h"
#include "pipeline/build_task.h"
#include "pipeline/store_merge.h"
#include "store/lws/container.h"
#include "store/lws/lws_header.h"
#include "store/store.h"
#include "tests/test_util.h"

namespace lw {
namespace {

struct Case {
  int width = 0, height = 0, depth = 1, channels = 1;
  bool is_float = false;
  PlanOptions options;
  std::string ext = "lws";  // or "exr": the float32 OpenEXR store
  std::string describe() const {
    return std::to_string(width) + "x" + std::to_string(height) + "x" + std::to_string(depth) + " c" +
           std::to_string(channels) + (is_float ? " float" : " 8-bit") + " tile " +
           std::to_string(options.tile_size) + " filter '" + options.filter + "' levels " +
           std::to_string(options.levels) + " transform '" + options.transform + "' ." + ext +
           (ext == "exr" ? " " + options.compression : "");
  }
};

// The input as a file: raw (gray, any depth) or a binary PPM (RGB, one slice).
std::vector<std::string> write_input(const Case& c, const std::string& dir, std::mt19937& rng) {
  std::uniform_int_distribution<int> byte(0, 255);
  if (c.channels == 3) {
    const std::string path = dir + "/in.ppm";
    std::ofstream f(path, std::ios::binary);
    f << "P6 " << c.width << " " << c.height << " 255\n";
    for (long long i = 0; i < 3LL * c.width * c.height; ++i) f.put(static_cast<char>(byte(rng)));
    return {path};
  }
  const std::string path = dir + "/in.raw";
  std::ofstream f(path, std::ios::binary);
  std::uniform_real_distribution<float> real(-100.f, 100.f);
  for (long long i = 0; i < 1LL * c.width * c.height * c.depth; ++i) {
    if (c.is_float) {
      const float v = real(rng);
      f.write(reinterpret_cast<const char*>(&v), 4);
    } else {
      f.put(static_cast<char>(byte(rng)));
    }
  }
  return {path};
}

PlanOptions with_raw(const Case& c) {
  PlanOptions o = c.options;
  if (c.channels == 1)
    o.raw = std::to_string(c.width) + "x" + std::to_string(c.height) + "x" + std::to_string(c.depth) +
            (c.is_float ? ":float32" : ":uint8");
  return o;
}

std::string one_machine(const std::vector<std::string>& inputs, const Case& c, const std::string& dir) {
  BuildPlan p;
  p.inputs = inputs;
  p.options = with_raw(c);
  const std::string out = dir + "/one." + c.ext;
  build_store(*open_plan_inputs(p), out, store_build_options(p.options, out));
  return out;
}

BuildPlan plan_of(const std::vector<std::string>& inputs, const Case& c, const std::string& dir, int tasks) {
  const std::string out = dir + "/planned" + std::to_string(tasks) + "." + c.ext;
  std::filesystem::remove_all(out + ".parts");
  return make_build_plan(inputs, out, with_raw(c), tasks, 0);  // no minimum: small images split too
}

std::string bytes_of(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

// Headers, decoded coefficients and coded bytes of every tile alike; "" or what differs.
std::string compare_stores(const std::string& a, const std::string& b) {
  const auto ra = open_store(a), rb = open_store(b);
  if (ra->parts() != rb->parts()) return "part counts differ";
  if (ra->header(0).codec == StoreCodec::kExr) {  // OpenEXR: the decoded coefficients, then the bytes
    for (int p = 0; p < ra->parts(); ++p) {
      const PartHeader& h = ra->header(p);
      if (to_attributes(h) != to_attributes(rb->header(p))) return "headers of part " + std::to_string(p) + " differ";
      const Rect all{0, 0, h.padded_width, h.padded_height};
      for (int c = 0; c < static_cast<int>(h.channels.size()); ++c) {
        std::vector<float> x(static_cast<size_t>(all.width) * all.height), y(x.size());
        ra->read(p, c, all, x.data(), all.width);
        rb->read(p, c, all, y.data(), all.width);
        if (std::memcmp(x.data(), y.data(), x.size() * 4) != 0)
          return "coefficients of part " + std::to_string(p) + " channel " + std::to_string(c) + " differ";
      }
    }
    return bytes_of(a) == bytes_of(b) ? "" : "the files differ";
  }
  ContainerReader ca(std::make_shared<FileByteSource>(a)), cb(std::make_shared<FileByteSource>(b));
  for (int p = 0; p < ra->parts(); ++p) {
    const PartHeader& h = ra->header(p);
    if (to_attributes(h) != to_attributes(rb->header(p))) return "headers of part " + std::to_string(p) + " differ";
    const Rect all{0, 0, h.padded_width, h.padded_height};
    for (int c = 0; c < static_cast<int>(h.channels.size()); ++c) {
      if (h.transform == TransformKind::kInteger) {
        std::vector<int32_t> x(static_cast<size_t>(all.width) * all.height), y(x.size());
        ra->read(p, c, all, x.data(), all.width);
        rb->read(p, c, all, y.data(), all.width);
        if (x != y) return "coefficients of part " + std::to_string(p) + " channel " + std::to_string(c) + " differ";
      } else {
        std::vector<float> x(static_cast<size_t>(all.width) * all.height), y(x.size());
        ra->read(p, c, all, x.data(), all.width);
        rb->read(p, c, all, y.data(), all.width);
        if (std::memcmp(x.data(), y.data(), x.size() * 4) != 0)
          return "coefficients of part " + std::to_string(p) + " channel " + std::to_string(c) + " differ";
      }
    }
    std::vector<uint8_t> u, v;
    for (int ty = 0; ty < ca.tiles_y(p); ++ty)
      for (int tx = 0; tx < ca.tiles_x(p); ++tx)
        for (int c = 0; c < ca.channels(p); ++c) {
          ca.read_blob(p, tx, ty, c, &u);
          cb.read_blob(p, tx, ty, c, &v);
          if (u != v) return "coded tile " + std::to_string(tx) + "," + std::to_string(ty) + " differs";
        }
  }
  return "";
}

// Tasks of the plan that own a block of columns, not whole rows.
int column_blocks(const BuildPlan& plan) {
  int n = 0;
  for (const PlanTask& t : plan.tasks) n += t.kind == "band" && t.col1 > 0;
  return n;
}

void run_all(const BuildPlan& plan) {
  for (size_t i = 0; i < plan.tasks.size(); ++i) run_build_task(plan, static_cast<int>(i));
  merge_plan(plan);
}

// The property over random cases: tiles, headers and coefficients equal.
TEST(BuildPlan, TilesEqualOneMachineBuildOverRandomCases) {
  std::mt19937 rng(2024);
  const std::string dir = test::temp_dir("build_plan_random");
  const char* filters[] = {"", "bior2.2", "haar", "bior3.3", "d4", "short-quadratic"};
  int banded = 0;
  for (int t = 0; t < 14; ++t) {
    Case c;
    c.channels = t % 5 == 4 ? 3 : 1;
    c.is_float = c.channels == 1 && t % 3 == 1;
    c.width = 40 + static_cast<int>(rng() % 400);
    c.height = 40 + static_cast<int>(rng() % 400);
    c.options.tile_size = 8 << (rng() % 3);
    c.options.filter = filters[rng() % 6];
    if (rng() % 2) c.options.levels = 1 + static_cast<int>(rng() % 4);
    if (t % 4 == 3 && !c.is_float) c.options.transform = "float";
    const auto inputs = write_input(c, dir, rng);
    std::string one;
    try {
      one = one_machine(inputs, c, dir);
    } catch (const IoError&) {
      continue;  // a depth this size cannot take: nothing to compare
    }
    for (int tasks : {1, 2, 7, 64}) {
      const BuildPlan plan = plan_of(inputs, c, dir, tasks);
      banded += plan.tasks.size() > 1 && plan.tasks[0].kind == "band";
      run_all(plan);
      EXPECT_EQ(compare_stores(one, plan.output), "") << c.describe() << ", " << tasks << " tasks";
    }
  }
  EXPECT_GT(banded, 10);  // most cases split into bands
}

// A band task reads its rows plus a halo, not the whole image.
TEST(BuildPlan, BandsReadTheirRowsAndAHalo) {
  std::mt19937 rng(5);
  Case c;
  c.width = 512;
  c.height = 512;
  c.options.tile_size = 16;
  const std::string dir = test::temp_dir("build_plan_halo");
  const BuildPlan plan = plan_of(write_input(c, dir, rng), c, dir, 8);
  ASSERT_GT(plan.stages, 1);
  for (const PlanTask& t : plan.tasks) {
    if (t.stage + 1 == plan.stages) continue;
    EXPECT_LE(t.read1 - t.read0, t.row1 - t.row0 + 16) << "task " << t.id;
    EXPECT_LE(t.read0, t.row0);
    EXPECT_GE(t.read1, t.row1);
  }
}

// SHA-256 of the merged store equals the one-machine build's (compared as
// bytes: equal bytes, equal digest). Needs deterministic tile order at
// commit (format3 branch): before it, tiles are in coding order.
void expect_byte_identical(const Case& c, const std::string& tag) {
  std::mt19937 rng(11);
  const std::string dir = test::temp_dir(tag);
  const auto inputs = write_input(c, dir, rng);
  const std::string one = one_machine(inputs, c, dir);
  for (int tasks : {1, 2, 7, 64}) {
    const BuildPlan plan = plan_of(inputs, c, dir, tasks);
    if (tasks > 1) EXPECT_GT(plan.tasks.size(), 1u);
    run_all(plan);
    EXPECT_EQ(compare_stores(one, plan.output), "") << tasks << " tasks";
    EXPECT_TRUE(bytes_of(one) == bytes_of(plan.output)) << tasks << " tasks: the files differ";
  }
}

TEST(BuildPlan, ImageByteIdenticalToBuild) {
  Case c;
  c.width = 300;  // padded to 304x256: bands split down to tiles of 8
  c.height = 256;
  c.options.tile_size = 8;
  expect_byte_identical(c, "build_plan_sha_image");
}

TEST(BuildPlan, VolumeByteIdenticalToBuild) {
  Case c;
  c.width = 96;
  c.height = 64;
  c.depth = 5;
  c.options.tile_size = 8;
  expect_byte_identical(c, "build_plan_sha_volume");
}

TEST(BuildPlan, ExrImageByteIdenticalToBuild) {
  Case c;
  c.width = 300;
  c.height = 256;
  c.options.tile_size = 8;
  c.ext = "exr";
  expect_byte_identical(c, "build_plan_sha_exr_image");
}

TEST(BuildPlan, ExrVolumeByteIdenticalToBuild) {
  Case c;
  c.width = 96;
  c.height = 64;
  c.depth = 5;
  c.options.tile_size = 8;
  c.ext = "exr";
  expect_byte_identical(c, "build_plan_sha_exr_volume");
}

// OpenEXR stores over random cases: every compression, gray and RGB, 8-bit
// and float input, images and small stacks, filters, depths, tile sizes:
// the merged file is the one-machine build's, byte for byte.
TEST(BuildPlan, ExrByteIdenticalToBuildOverRandomCases) {
  std::mt19937 rng(4242);
  const std::string dir = test::temp_dir("build_plan_exr_random");
  const char* filters[] = {"", "bior2.2", "haar", "bior3.3", "d4", "short-quadratic"};
  const char* compressions[] = {"zip", "zips", "piz", "none"};
  int banded = 0;
  for (int t = 0; t < 12; ++t) {
    Case c;
    c.ext = "exr";
    c.channels = t % 4 == 2 ? 3 : 1;
    c.is_float = c.channels == 1 && t % 3 == 1;
    c.depth = c.channels == 1 && t % 5 == 3 ? 2 : 1;
    c.width = 40 + static_cast<int>(rng() % 360);
    c.height = 40 + static_cast<int>(rng() % 360);
    if (t % 3) {  // tile-aligned levels (both sides): bands and stages
      c.width = (c.width + 63) / 64 * 64 - static_cast<int>(rng() % 3);
      c.height = (c.height + 63) / 64 * 64 - static_cast<int>(rng() % 3);
    }
    c.options.tile_size = 8 << (rng() % 3);
    c.options.filter = filters[rng() % 6];
    c.options.compression = compressions[t % 4];
    if (rng() % 2) c.options.levels = 2 + static_cast<int>(rng() % 3);
    const auto inputs = write_input(c, dir, rng);
    std::string one;
    try {
      one = one_machine(inputs, c, dir);
    } catch (const IoError&) {
      continue;  // a depth this size cannot take: nothing to compare
    }
    for (int tasks : {1, 2, 7, 64}) {
      const BuildPlan plan = plan_of(inputs, c, dir, tasks);
      banded += plan.tasks.size() > 1 && plan.tasks[0].kind == "band";
      run_all(plan);
      EXPECT_EQ(compare_stores(one, plan.output), "") << c.describe() << ", " << tasks << " tasks";
    }
  }
  EXPECT_GT(banded, 10);  // most cases split into bands
}

// Tasks killed with SIGKILL at random moments and run again: the same store.
void expect_same_after_kills(const Case& c, const std::string& tag, bool blocks = false) {
  std::mt19937 rng(77);
  const std::string dir = test::temp_dir(tag);
  const auto inputs = write_input(c, dir, rng);
  const std::string one = one_machine(inputs, c, dir);
  const BuildPlan plan = plan_of(inputs, c, dir, 7);
  if (blocks) EXPECT_GT(column_blocks(plan), 0) << "no column blocks to kill";
  int killed = 0;
  for (size_t i = 0; i < plan.tasks.size(); ++i) {
    if (rng() % 2) {
      std::fflush(nullptr);
      const pid_t pid = fork();
      if (pid == 0) {
        try {
          run_build_task(plan, static_cast<int>(i));
        } catch (...) {
        }
        _exit(0);
      }
      usleep(static_cast<useconds_t>(rng() % 4000));
      kill(pid, SIGKILL);
      int status = 0;
      waitpid(pid, &status, 0);
      killed += WIFSIGNALED(status);
    }
    run_build_task(plan, static_cast<int>(i));
    if (rng() % 3 == 0) run_build_task(plan, static_cast<int>(i));  // and once more: idempotent
  }
  merge_plan(plan);
  EXPECT_GT(killed, 0);
  EXPECT_EQ(compare_stores(one, plan.output), "");
  EXPECT_TRUE(bytes_of(one) == bytes_of(plan.output)) << "the files differ";
}

TEST(BuildPlan, KilledTasksRunAgainGiveTheSameStore) {
  Case c;
  c.width = 640;
  c.height = 512;
  c.options.tile_size = 16;
  expect_same_after_kills(c, "build_plan_kill");
}

TEST(BuildPlan, ExrKilledTasksRunAgainGiveTheSameStore) {
  Case c;
  c.width = 640;
  c.height = 512;
  c.options.tile_size = 16;
  c.ext = "exr";
  expect_same_after_kills(c, "build_plan_kill_exr");
  c.depth = 3;  // and a volume of fewer slices than tasks
  c.width = 256;
  c.height = 256;
  expect_same_after_kills(c, "build_plan_kill_exr_volume");
}

TEST(BuildPlan, BlocksKilledTasksRunAgainGiveTheSameStore) {
  Case c;
  c.width = 2048;  // wide: 7 column blocks
  c.height = 256;
  c.options.tile_size = 16;
  expect_same_after_kills(c, "build_plan_kill_blocks", true);
  c.ext = "exr";
  expect_same_after_kills(c, "build_plan_kill_blocks_exr", true);
}

// A task whose inputs are not there yet stops with one line saying which;
// so does a merge before every task is done.
TEST(BuildPlan, MissingInputsAreNamed) {
  std::mt19937 rng(3);
  Case c;
  c.width = 512;
  c.height = 512;
  c.options.tile_size = 16;
  const std::string dir = test::temp_dir("build_plan_missing");
  const BuildPlan plan = plan_of(write_input(c, dir, rng), c, dir, 4);
  ASSERT_GT(plan.stages, 1);
  const PlanTask& last = plan.tasks.back();
  ASSERT_FALSE(last.needs.empty());
  try {
    run_build_task(plan, last.id);
    FAIL() << "ran without its inputs";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("needs task " + std::to_string(last.needs[0]) + " is not done yet"),
              std::string::npos)
        << e.what();
  }
  try {
    merge_plan(plan);
    FAIL() << "merged without the tasks";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot merge: task 0 is not done yet"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(plan.output));
}

// A damaged OpenEXR part file (cut short, or not OpenEXR at all) stops the
// merge with an error naming it, and leaves no store.
TEST(BuildPlan, ExrDamagedPartFileIsNamed) {
  std::mt19937 rng(8);
  Case c;
  c.width = 512;
  c.height = 512;
  c.options.tile_size = 16;
  c.ext = "exr";
  const std::string dir = test::temp_dir("build_plan_exr_damaged");
  const BuildPlan plan = plan_of(write_input(c, dir, rng), c, dir, 4);
  ASSERT_EQ(plan.tasks[0].kind, "band");
  for (size_t i = 0; i < plan.tasks.size(); ++i) run_build_task(plan, static_cast<int>(i));
  const std::string part = plan.tasks[0].part_file;
  const std::string good = bytes_of(part);
  for (const std::string& bad : {good.substr(0, good.size() / 2), good.substr(0, 200), std::string(good.size(), 'x')}) {
    {
      std::ofstream f(part, std::ios::binary | std::ios::trunc);
      f << bad;
    }
    try {
      merge_plan(plan);
      ADD_FAILURE() << "merged a damaged part file of " << bad.size() << " bytes";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(plan.output));
  }
}

// --tasks is the most: no task gets less than min_task_samples of work
// (samples of the slice for bands, of the stack for slice ranges), except
// a plan of one task; and a minimum of 0 leaves --tasks alone.
TEST(BuildPlan, NoMoreTasksThanTheWorkJustifies) {
  std::mt19937 rng(31);
  const std::string dir = test::temp_dir("build_plan_min_work");
  for (int round = 0; round < 12; ++round) {
    Case c;
    c.width = 64 + static_cast<int>(rng() % 500);
    c.height = 64 + static_cast<int>(rng() % 500);
    c.depth = round % 3 == 2 ? 2 + static_cast<int>(rng() % 6) : 1;
    c.options.tile_size = 8;
    const auto inputs = write_input(c, dir, rng);
    const long long slice = static_cast<long long>(c.width) * c.height;
    const long long min = 1 + static_cast<long long>(rng() % (slice * c.depth));
    const int tasks = 2 + static_cast<int>(rng() % 40);
    const BuildPlan plan = make_build_plan(inputs, dir + "/min.lws", with_raw(c), tasks, min);
    SCOPED_TRACE(c.describe() + ", min " + std::to_string(min) + ", tasks " + std::to_string(tasks));
    int first_stage = 0;
    for (const PlanTask& t : plan.tasks) first_stage += t.stage == 0;
    const long long work = slice * c.depth;
    EXPECT_LE(first_stage, tasks);
    if (first_stage > 1) EXPECT_LE(min * first_stage, work) << first_stage << " tasks in stage 0";
    if (plan.tasks[0].kind == "band") EXPECT_LE(min * (first_stage / c.depth), slice);
    // Without a minimum, the same input splits as --tasks asks.
    const BuildPlan all = make_build_plan(inputs, dir + "/min.lws", with_raw(c), tasks, 0);
    int all_first = 0;
    for (const PlanTask& t : all.tasks) all_first += t.stage == 0;
    EXPECT_GE(all_first, first_stage);
    if (min > slice * c.depth / 2) EXPECT_EQ(plan.tasks.size(), 1u) << "work for under two tasks";
  }
}

// Blocks: random wide, tall and square images, tile-aligned at some
// levels so that stages split, every filter, depths, tiles, transforms,
// gray, RGB and 2-slice stacks, both formats, N = 1, 2, 7, 64: the merged
// file is build's, byte for byte, and many plans do split columns.
TEST(BuildPlan, BlocksByteIdenticalToBuildOverRandomCases) {
  std::mt19937 rng(2026);
  const std::string dir = test::temp_dir("build_plan_blocks");
  const char* filters[] = {"", "bior2.2", "haar", "bior3.3", "d4", "short-quadratic"};
  int blocked = 0, plans = 0;
  for (int t = 0; t < 14; ++t) {
    Case c;
    c.ext = t % 4 == 3 ? "exr" : "lws";
    c.channels = t % 5 == 2 ? 3 : 1;
    c.is_float = c.channels == 1 && t % 3 == 1;
    c.depth = c.channels == 1 && t % 6 == 4 ? 2 : 1;
    c.options.tile_size = 8 << (rng() % 2);
    const int unit = 4 * c.options.tile_size;
    const int rows = 1 + static_cast<int>(rng() % 4), wide = t % 3 == 2 ? 1 : 2 + static_cast<int>(rng() % 5);
    c.height = rows * unit - static_cast<int>(rng() % 3);
    c.width = rows * wide * unit - static_cast<int>(rng() % 3);
    if (t % 7 == 5) std::swap(c.width, c.height);  // tall: bands
    c.options.filter = filters[rng() % 6];
    if (rng() % 2) c.options.levels = 2 + static_cast<int>(rng() % 3);
    if (t % 4 == 1 && !c.is_float && c.ext == "lws") c.options.transform = "float";
    const auto inputs = write_input(c, dir, rng);
    std::string one;
    try {
      one = one_machine(inputs, c, dir);
    } catch (const IoError&) {
      continue;  // a depth this size cannot take: nothing to compare
    }
    for (int tasks : {1, 2, 7, 64}) {
      const BuildPlan plan = plan_of(inputs, c, dir, tasks);
      blocked += column_blocks(plan) > 0;
      ++plans;
      run_all(plan);
      EXPECT_EQ(compare_stores(one, plan.output), "") << c.describe() << ", " << tasks << " tasks";
      EXPECT_TRUE(bytes_of(one) == bytes_of(plan.output)) << c.describe() << ", " << tasks << " tasks: the files differ";
    }
  }
  EXPECT_GT(blocked, plans / 3) << "of " << plans << " plans";
}

// The planner's rule: the most tasks, then the shortest cuts: a wide image
// splits into columns, a tall one into bands, a big count into a grid.
// Every block's halo holds its columns, on the whole image's phase, and
// the blocks of a stage cover the image once.
TEST(BuildPlan, BlocksFollowTheShape) {
  std::mt19937 rng(6);
  const std::string dir = test::temp_dir("build_plan_shape");
  const auto grid = [](const BuildPlan& p) {
    std::set<std::pair<int, int>> rows, cols;
    for (const PlanTask& t : p.tasks)
      if (t.stage == 0) {
        rows.insert({t.row0, t.row1});
        cols.insert({t.col0, t.col1});
      }
    return std::make_pair(rows.size(), cols.size());
  };
  Case c;
  c.options.tile_size = 16;
  c.options.levels = 4;
  c.width = 4096;
  c.height = 256;
  BuildPlan p = plan_of(write_input(c, dir, rng), c, dir, 8);
  EXPECT_EQ(grid(p), std::make_pair(size_t{1}, size_t{8})) << "wide: columns";
  for (const PlanTask& t : p.tasks) {
    if (t.stage != 0) continue;
    const int step = 1 << (t.last_level - t.first_level + 1);
    EXPECT_LE(t.read_col0, t.col0);
    EXPECT_GE(t.read_col1, t.col1);
    EXPECT_EQ(t.read_col0 % step, 0);
    EXPECT_TRUE(t.read_col1 % step == 0 || t.read_col1 == 4096);
    EXPECT_LE(t.read_col1 - t.read_col0, t.col1 - t.col0 + 2 * 16 * step) << "task " << t.id;
    EXPECT_EQ(t.col0 % (16 * step), 0);
  }
  std::swap(c.width, c.height);
  p = plan_of(write_input(c, dir, rng), c, dir, 8);
  EXPECT_EQ(grid(p), std::make_pair(size_t{8}, size_t{1})) << "tall: bands";
  EXPECT_EQ(column_blocks(p), 0);
  c.width = c.height = 2048;
  p = plan_of(write_input(c, dir, rng), c, dir, 64);
  EXPECT_EQ(grid(p), std::make_pair(size_t{8}, size_t{8})) << "square, 64 tasks: a grid";
  long long area = 0;
  for (const PlanTask& t : p.tasks)
    if (t.stage == 0) area += static_cast<long long>(t.row1 - t.row0) * (t.col1 - t.col0);
  EXPECT_EQ(area, 2048LL * 2048);
  // 64 rows are two bands of 2 tiles of 16: columns give the 16 tasks.
  c.width = 1024;
  c.height = 64;
  c.options.levels = 2;
  p = plan_of(write_input(c, dir, rng), c, dir, 16);
  EXPECT_EQ(grid(p).first * grid(p).second, 16u);
}

// A source that decodes whole rows for any window (a PPM here, as a
// striped TIFF) is cut in rows at stage 0 where rows give the tasks: each
// column block would decode every row of its band. The same wide image as
// raw (read column by column) gets column blocks. Byte-identical either way.
TEST(BuildPlan, WholeRowSourcesGetRowBandsFirst) {
  std::mt19937 rng(21);
  const std::string dir = test::temp_dir("build_plan_whole_rows");
  const auto stage0_grid = [](const BuildPlan& p) {
    std::set<std::pair<int, int>> rows, cols;
    for (const PlanTask& t : p.tasks)
      if (t.stage == 0) {
        rows.insert({t.row0, t.row1});
        cols.insert({t.col0, t.col1});
      }
    return std::make_pair(rows.size(), cols.size());
  };
  Case c;
  c.options.tile_size = 16;
  c.options.levels = 4;
  c.width = 4096;
  c.height = 256;
  const auto raw = write_input(c, dir, rng);
  EXPECT_EQ(stage0_grid(plan_of(raw, c, dir, 8)), std::make_pair(size_t{1}, size_t{8})) << "raw: columns";
  c.channels = 3;  // a PPM
  const auto ppm = write_input(c, dir, rng);
  const BuildPlan bands = plan_of(ppm, c, dir, 8);
  EXPECT_EQ(stage0_grid(bands), std::make_pair(size_t{8}, size_t{1})) << "PPM: row bands";
  run_all(bands);
  const std::string one = one_machine(ppm, c, dir);
  EXPECT_TRUE(bytes_of(one) == bytes_of(bands.output)) << "the files differ";
  // Rows alone cannot give 16 tasks of 64 rows: columns still do.
  c.width = 1024;
  c.height = 64;
  c.options.levels = 2;
  const BuildPlan blocks = plan_of(write_input(c, dir, rng), c, dir, 16);
  EXPECT_EQ(stage0_grid(blocks).first * stage0_grid(blocks).second, 16u);
}

// A block of the second stage needs the blocks whose coarse samples its
// window overlaps; one of their coarse files missing: one line naming it.
TEST(BuildPlan, BlockMissingCoarseFileIsNamed) {
  std::mt19937 rng(12);
  Case c;
  c.width = 1024;  // 2 x 32 blocks of 64x32, one level; then 16 blocks of the coarse image
  c.height = 128;
  c.options.tile_size = 16;
  c.options.levels = 4;
  const std::string dir = test::temp_dir("build_plan_block_missing");
  const auto inputs = write_input(c, dir, rng);
  const BuildPlan plan = plan_of(inputs, c, dir, 64);
  ASSERT_GT(column_blocks(plan), 0);
  ASSERT_GT(plan.stages, 1);
  const PlanTask* later = nullptr;
  for (const PlanTask& t : plan.tasks)
    if (t.stage == 1 && !later) later = &t;
  ASSERT_TRUE(later);
  ASSERT_LT(later->needs.size(), static_cast<size_t>(std::count_if(plan.tasks.begin(), plan.tasks.end(),
                                                                     [](const PlanTask& t) { return t.stage == 0; })))
      << "a block needs only its neighbours";
  for (const PlanTask& t : plan.tasks)
    if (t.stage == 0) run_build_task(plan, t.id);
  const PlanTask& gone = plan.tasks[later->needs.back()];
  std::filesystem::remove(gone.coarse_file);
  try {
    run_build_task(plan, later->id);
    FAIL() << "ran without a coarse file";
  } catch (const IoError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("needs task " + std::to_string(gone.id) + " is not done yet: no " + gone.coarse_file),
              std::string::npos)
        << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
  EXPECT_FALSE(std::filesystem::exists(later->part_file));
  run_build_task(plan, gone.id);  // run again: the rest goes through
  for (const PlanTask& t : plan.tasks)
    if (t.stage > 0) run_build_task(plan, t.id);
  merge_plan(plan);
  EXPECT_EQ(compare_stores(one_machine(inputs, c, dir), plan.output), "");
}

// The plan survives its JSON.
TEST(BuildPlan, JsonRoundTrip) {
  std::mt19937 rng(9);
  Case c;
  c.width = 256;
  c.height = 256;
  c.options.tile_size = 8;
  const std::string dir = test::temp_dir("build_plan_json");
  const BuildPlan plan = plan_of(write_input(c, dir, rng), c, dir, 7);
  write_build_plan(plan, dir + "/plan.json");
  EXPECT_EQ(build_plan_json(read_build_plan(dir + "/plan.json")), build_plan_json(plan));
  c.width = 2048;  // and a plan of blocks
  const BuildPlan blocks = plan_of(write_input(c, dir, rng), c, dir, 7);
  ASSERT_GT(column_blocks(blocks), 0);
  write_build_plan(blocks, dir + "/blocks.json");
  EXPECT_EQ(build_plan_json(read_build_plan(dir + "/blocks.json")), build_plan_json(blocks));
  EXPECT_NE(build_plan_json(blocks).find("\"read_cols\""), std::string::npos);
}

}  // namespace
}  // namespace lw
