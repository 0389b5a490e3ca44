#include "pipeline/context_tiles.h"

#include <algorithm>
#include <cmath>

#include "common/io_error.h"
#include "pipeline/reconstruct.h"

namespace lw {

void ContextTileGrid::rect(int column, int row, int* x, int* y, int* w, int* h) const {
  *x = column * tile_size;
  *y = row * tile_size;
  *w = std::min(tile_size, width - *x);
  *h = std::min(tile_size, height - *y);
}

std::vector<ContextTile> ContextTileGrid::covering(double x0, double y0, double x1, double y1) const {
  std::vector<ContextTile> out;
  if (width <= 0 || height <= 0) return out;
  const auto index = [&](double v, int n) { return std::clamp(static_cast<int>(std::floor(v / tile_size)), 0, n - 1); };
  x0 = std::max(0.0, x0);
  y0 = std::max(0.0, y0);
  x1 = std::min<double>(width, x1);
  y1 = std::min<double>(height, y1);
  if (x1 <= x0 || y1 <= y0) return out;
  const int c0 = index(x0, columns()), c1 = index(std::nextafter(x1, x0), columns());
  const int r0 = index(y0, rows()), r1 = index(std::nextafter(y1, y0), rows());
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c) out.push_back({level, c, r});
  return out;
}

ContextTileGrid context_tile_grid(const PartHeader& h, int level, int tile_size) {
  const LevelExtent e = original_extent(h, level);
  ContextTileGrid g;
  g.level = level;
  g.tile_size = tile_size;
  g.width = e.width;
  g.height = e.height;
  return g;
}

Image reconstruct_context_tile(const StoreReader& store, int part, const ContextTileGrid& grid, const ContextTile& t) {
  int x, y, w, h;
  grid.rect(t.column, t.row, &x, &y, &w, &h);
  if (w <= 0 || h <= 0)
    throw IoError(store.name(), "context tile " + std::to_string(t.column) + "," + std::to_string(t.row) + " of level " +
                                    std::to_string(t.level) + " is outside the level");
  const PartHeader& ph = store.header(part);
  if (ph.layout != Layout::kBalanced || ph.fit != Fit::kPad) {
    // No window reconstruction for these: the whole level, cropped.
    const Image whole = reconstruct_level(store, part, t.level);
    Image img;
    img.width = w;
    img.height = h;
    img.channel_names = whole.channel_names;
    img.pixel_type = whole.pixel_type;
    img.planes.resize(static_cast<size_t>(w) * h * whole.channels());
    for (int c = 0; c < whole.channels(); ++c)
      for (int yy = 0; yy < h; ++yy)
        std::copy_n(whole.plane(c) + static_cast<size_t>(y + yy) * whole.width + x, w,
                    img.plane(c) + static_cast<size_t>(yy) * w);
    return img;
  }
  // A window of the level itself (r = 0), from the coarsest level down.
  return reconstruct_roi(store, part, RoiRequest{t.level, x, y, w, h, 0});
}

}  // namespace lw
