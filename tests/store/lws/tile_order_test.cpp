#include "store/lws/tile_order.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <set>
#include <vector>

#include "wavelet/balanced_scheme.h"
#include "wavelet/roi.h"

namespace lw {
namespace {

// Interleaved bits, x the low one: Morton order of a power-of-two square.
uint64_t interleave(uint32_t x, uint32_t y) {
  uint64_t code = 0;
  for (int b = 0; b < 32; ++b) code |= (static_cast<uint64_t>((x >> b) & 1) << (2 * b)) |
                                       (static_cast<uint64_t>((y >> b) & 1) << (2 * b + 1));
  return code;
}

// Property over random grids (squares, strips, one tile): the walk visits
// every tile once, in increasing Morton code, and the rank of each tile is
// its place in the walk.
TEST(TileOrder, RankIsThePlaceInTheWalkForAnyGrid) {
  std::mt19937 rng(7);
  std::vector<std::pair<uint32_t, uint32_t>> grids = {{1, 1}, {1, 300}, {300, 1}, {64, 64}, {65, 63}, {1000, 3}};
  for (int i = 0; i < 40; ++i) grids.emplace_back(1 + rng() % 90, 1 + rng() % 90);
  for (const auto& [w, h] : grids) {
    SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
    std::vector<int> seen(static_cast<size_t>(w) * h, 0);
    uint64_t place = 0, last_code = 0;
    for_each_tile_in_morton_order(w, h, [&](uint32_t x, uint32_t y) {
      ASSERT_LT(x, w);
      ASSERT_LT(y, h);
      ++seen[static_cast<size_t>(y) * w + x];
      const uint64_t code = interleave(x, y);
      if (place > 0) EXPECT_GT(code, last_code);
      last_code = code;
      EXPECT_EQ(morton_rank(x, y, w, h), place);
      ++place;
    });
    EXPECT_EQ(place, static_cast<uint64_t>(w) * h);
    for (int n : seen) EXPECT_EQ(n, 1);
  }
}

TEST(TileOrder, PowerOfTwoSquaresAreBitInterleaving) {
  for (uint32_t side : {1u, 2u, 8u, 64u})
    for (uint32_t y = 0; y < side; ++y)
      for (uint32_t x = 0; x < side; ++x) EXPECT_EQ(morton_rank(x, y, side, side), interleave(x, y));
  // Bricks: every aligned 8x8 block is one run of 64 ranks.
  for (uint32_t by = 0; by < 4; ++by)
    for (uint32_t bx = 0; bx < 4; ++bx) {
      const uint64_t first = morton_rank(8 * bx, 8 * by, 32, 32);
      EXPECT_EQ(first % 64, 0u);
      for (uint32_t y = 0; y < 8; ++y)
        for (uint32_t x = 0; x < 8; ++x) EXPECT_EQ(morton_rank(8 * bx + x, 8 * by + y, 32, 32) / 64, first / 64);
    }
}

TEST(TileOrder, HugeGridsRankWithoutOverflow) {
  const uint32_t big = 0x7fffffff;
  EXPECT_EQ(morton_rank(0, 0, big, big), 0u);
  EXPECT_EQ(morton_rank(big - 1, big - 1, big, big), static_cast<uint64_t>(big) * big - 1);
  EXPECT_EQ(morton_rank(0, 1, big, 2), 2u);  // (0,0),(1,0) first
}


// Reads of a sorted set of tile positions when gaps of up to `gap` tiles
// are read through (as the remote source merges gaps of up to 256 KiB):
// gap 0 counts the contiguous runs.
int reads_of(std::vector<uint64_t> positions, uint64_t gap) {
  std::sort(positions.begin(), positions.end());
  int reads = 0;
  for (size_t i = 0; i < positions.size(); ++i) reads += (i == 0 || positions[i] > positions[i - 1] + 1 + gap) ? 1 : 0;
  return reads;
}

// The layout's purpose: the tiles a 512x512 window reads (its footprint in
// the Figure-1 layout, every level from the coarsest) lie close together in
// Morton order: with the remote source's gap merging (256 KiB: about 32
// tiles of a photograph's store, 64x64 tiles of three channels at ~5.5 KiB
// a tile) they take a few reads, where grid order needs one per tile row
// of every band. A 32768x32768 image in
// 64x64 tiles (a 512x512 grid), windows at output levels 0, 2 and 4, two
// levels up from their context level.
TEST(TileOrder, AWindowIsAFewRunsOfTheFile) {
  const int side = 32768, tile = 64, levels = 7, grid = side / tile;
  const uint64_t gap = 32;
  const int windows = 32;
  RoiReconstructor<float> roi(BalancedScheme::of("short-quadratic"), side, side, levels);
  std::mt19937 rng(3);
  for (int out_level : {0, 2, 4}) {
    long long tiles_sum = 0, morton_runs = 0, morton_reads = 0, row_runs = 0, row_reads = 0;
    int worst_morton = 0, worst_rows = 0;
    for (int trial = 0; trial < windows; ++trial) {
      RoiRequest q;
      q.levels_up = 2;
      q.level = out_level + q.levels_up;
      q.width = q.height = 512 >> q.levels_up;
      const int level_side = side >> q.level;
      q.x = static_cast<int>(rng() % (level_side - q.width));
      q.y = static_cast<int>(rng() % (level_side - q.height));
      std::set<std::pair<int, int>> tiles;
      for (const Rect& r : roi.footprint(q, false))
        for (int ty = r.y / tile; ty <= (r.y + r.height - 1) / tile; ++ty)
          for (int tx = r.x / tile; tx <= (r.x + r.width - 1) / tile; ++tx) tiles.insert({tx, ty});
      std::vector<uint64_t> morton, rows;
      for (const auto& [tx, ty] : tiles) {
        morton.push_back(morton_rank(tx, ty, grid, grid));
        rows.push_back(static_cast<uint64_t>(ty) * grid + tx);
      }
      tiles_sum += static_cast<long long>(tiles.size());
      morton_runs += reads_of(morton, 0), row_runs += reads_of(rows, 0);
      morton_reads += reads_of(morton, gap), row_reads += reads_of(rows, gap);
      worst_morton = std::max(worst_morton, reads_of(morton, gap));
      worst_rows = std::max(worst_rows, reads_of(rows, gap));
    }
    std::printf(
        "output level %d, mean of %d windows: %.0f tiles; Morton %.1f runs, %.1f reads (worst %d); grid order %.1f "
        "runs, %.1f reads (worst %d)\n",
        out_level, windows, double(tiles_sum) / windows, double(morton_runs) / windows, double(morton_reads) / windows,
        worst_morton, double(row_runs) / windows, double(row_reads) / windows, worst_rows);
    EXPECT_LE(morton_reads * 3, row_reads * 2) << "level " << out_level;  // at least a third fewer reads
    EXPECT_LE(worst_morton, worst_rows) << "level " << out_level;
  }
}

}  // namespace
}  // namespace lw
