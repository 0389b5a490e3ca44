// streaming_tile_order (pipeline/streaming_tile_order.h) against the files
// build_store writes: the tiles of every part of a one-machine OpenEXR
// build lie in the file in exactly the computed order, over random sizes,
// tile sizes, filters, depths, channel counts and slices.
#include "pipeline/streaming_tile_order.h"

#include <gtest/gtest.h>
#include <openexr.h>

#include <algorithm>
#include <fstream>
#include <random>

#include "common/io_error.h"
#include "pipeline/build_plan.h"
#include "store/store.h"
#include "tests/test_util.h"
#include "wavelet/filter_set.h"

namespace lw {
namespace {

// Part p's tiles in the order of their chunks in the file (OpenEXRCore).
std::vector<std::pair<int, int>> file_order(const std::string& path, int p, int gx, int gy) {
  exr_context_t c = nullptr;
  EXPECT_EQ(exr_start_read(&c, path.c_str(), nullptr), EXR_ERR_SUCCESS);
  std::vector<std::pair<uint64_t, std::pair<int, int>>> at;
  for (int ty = 0; ty < gy; ++ty)
    for (int tx = 0; tx < gx; ++tx) {
      exr_chunk_info_t ci;
      EXPECT_EQ(exr_read_tile_chunk_info(c, p, tx, ty, 0, 0, &ci), EXR_ERR_SUCCESS);
      at.push_back({ci.data_offset, {tx, ty}});
    }
  exr_finish(&c);
  std::sort(at.begin(), at.end());
  std::vector<std::pair<int, int>> order;
  for (const auto& a : at) order.push_back(a.second);
  return order;
}

TEST(StreamingTileOrder, IsTheOneMachineBuildsFileOrder) {
  std::mt19937 rng(31);
  const std::string dir = test::temp_dir("streaming_tile_order");
  const char* filters[] = {"", "bior2.2", "haar", "bior3.3", "d4", "bior4.4"};
  int checked = 0;
  for (int t = 0; t < 24; ++t) {
    const int W = 24 + static_cast<int>(rng() % 300), H = 24 + static_cast<int>(rng() % 300);
    const int depth = t % 4 == 3 ? 2 : 1, C = t % 3 == 2 ? 3 : 1;
    PlanOptions po;
    po.tile_size = 8 << (rng() % 3);
    po.filter = filters[rng() % 6];
    if (rng() % 2) po.levels = 1 + static_cast<int>(rng() % 5);
    std::string in;
    if (C == 3) {
      in = dir + "/in.ppm";
      std::ofstream f(in, std::ios::binary);
      f << "P6 " << W << " " << H << " 255\n";
      for (long long i = 0; i < 3LL * W * H; ++i) f.put(static_cast<char>(rng()));
      po.raw.clear();
    } else {
      in = dir + "/in.raw";
      std::ofstream f(in, std::ios::binary);
      for (long long i = 0; i < 1LL * W * H * depth; ++i) f.put(static_cast<char>(rng()));
      po.raw = std::to_string(W) + "x" + std::to_string(H) + "x" + std::to_string(depth) + ":uint8";
    }
    BuildPlan plan;
    plan.inputs = {in};
    plan.options = po;
    const std::string out = dir + "/one.exr";
    try {
      build_store(*open_plan_inputs(plan), out, store_build_options(po, out));
    } catch (const IoError&) {
      continue;  // a depth this size cannot take
    }
    const auto store = open_store(out);
    for (int p = 0; p < store->parts(); ++p) {
      const PartHeader& h = store->header(p);
      const int T = h.tile_size, gx = (h.padded_width + T - 1) / T, gy = (h.padded_height + T - 1) / T;
      EXPECT_EQ(streaming_tile_order(BalancedScheme::of(find_filter_set(h.filter)), h.padded_width, h.padded_height, T,
                                     h.levels),
                file_order(out, p, gx, gy))
          << W << "x" << H << "x" << depth << " c" << C << " tile " << T << " filter '" << h.filter << "' levels "
          << h.levels << " part " << p;
      ++checked;
    }
  }
  EXPECT_GT(checked, 20);
}

}  // namespace
}  // namespace lw
