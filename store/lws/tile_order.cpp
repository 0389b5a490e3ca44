#include "store/lws/tile_order.h"

#include <algorithm>

namespace lw {

namespace {

// The side of the smallest power-of-two square that holds the grid.
uint64_t enclosing_side(uint32_t tiles_x, uint32_t tiles_y) {
  uint64_t side = 1;
  while (side < tiles_x || side < tiles_y) side <<= 1;
  return side;
}

// Grid tiles inside the square of side s at (x0, y0).
uint64_t tiles_in(uint64_t x0, uint64_t y0, uint64_t s, uint32_t tiles_x, uint32_t tiles_y) {
  if (x0 >= tiles_x || y0 >= tiles_y) return 0;
  return (std::min<uint64_t>(tiles_x, x0 + s) - x0) * (std::min<uint64_t>(tiles_y, y0 + s) - y0);
}

void visit_square(uint64_t x0, uint64_t y0, uint64_t s, uint32_t tiles_x, uint32_t tiles_y,
                  const std::function<void(uint32_t, uint32_t)>& visit) {
  if (x0 >= tiles_x || y0 >= tiles_y) return;
  if (s == 1) {
    visit(static_cast<uint32_t>(x0), static_cast<uint32_t>(y0));
    return;
  }
  const uint64_t h = s / 2;
  visit_square(x0, y0, h, tiles_x, tiles_y, visit);
  visit_square(x0 + h, y0, h, tiles_x, tiles_y, visit);
  visit_square(x0, y0 + h, h, tiles_x, tiles_y, visit);
  visit_square(x0 + h, y0 + h, h, tiles_x, tiles_y, visit);
}

}  // namespace

uint64_t morton_rank(uint32_t tx, uint32_t ty, uint32_t tiles_x, uint32_t tiles_y) {
  uint64_t rank = 0, x0 = 0, y0 = 0;
  for (uint64_t s = enclosing_side(tiles_x, tiles_y); s > 1; s /= 2) {
    const uint64_t h = s / 2;
    const bool right = tx >= x0 + h, below = ty >= y0 + h;
    // Quadrants in Morton order: top-left, top-right, bottom-left,
    // bottom-right; the tiles of those before the point's come before it.
    const int quadrant = (right ? 1 : 0) + (below ? 2 : 0);
    for (int q = 0; q < quadrant; ++q) rank += tiles_in(x0 + (q & 1) * h, y0 + (q >> 1) * h, h, tiles_x, tiles_y);
    if (right) x0 += h;
    if (below) y0 += h;
  }
  return rank;
}

void for_each_tile_in_morton_order(uint32_t tiles_x, uint32_t tiles_y,
                                   const std::function<void(uint32_t, uint32_t)>& visit) {
  visit_square(0, 0, enclosing_side(tiles_x, tiles_y), tiles_x, tiles_y, visit);
}

}  // namespace lw
