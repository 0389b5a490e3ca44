#include "store/lws/tile_order.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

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

}  // namespace
}  // namespace lw
