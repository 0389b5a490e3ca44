// The order in which store format 3 lays out a part's tiles: Morton
// (Z-order) over the tile grid, x the low bit. Morton order is hierarchical:
// every aligned 8x8 block of tiles (a brick) is one run of 64 tiles, every
// aligned 64x64 block one run of 64 bricks, so a window's tiles are a few
// contiguous runs of the file, where row order would give one run per tile
// row. Grids that are not a power-of-two square keep the order of the
// enclosing square and skip the positions outside the grid, so the rank of a
// tile is the number of grid tiles that come before it.
#pragma once
#include <cstdint>
#include <functional>

namespace lw {

// The position of tile (tx, ty) in the Morton order of a tiles_x x tiles_y
// grid: 0 .. tiles_x * tiles_y - 1. O(log(max(tiles_x, tiles_y))).
// tx, ty inside the grid (the caller checks).
uint64_t morton_rank(uint32_t tx, uint32_t ty, uint32_t tiles_x, uint32_t tiles_y);

// Calls visit(tx, ty) for every tile of the grid in Morton order.
void for_each_tile_in_morton_order(uint32_t tiles_x, uint32_t tiles_y,
                                   const std::function<void(uint32_t, uint32_t)>& visit);

}  // namespace lw
