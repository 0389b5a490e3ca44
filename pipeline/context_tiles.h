// Context tiles: a level of a store's part cut into square tiles, each
// reconstructed on its own from only the store tiles it needs (a query
// window at r = 0, wavelet/roi.h), so a viewer showing part of a fine level
// decodes what it shows, not the whole level. Tiles cover the samples of the
// level that cover the original image (original_extent); edge tiles are
// smaller. A tile's samples equal the same rectangle of reconstruct_level.
#pragma once
#include <vector>

#include "common/image.h"
#include "store/store.h"

namespace lw {

struct ContextTile {
  int level = 0;
  int column = 0, row = 0;  // tile index: top-left at (column, row) * tile size
};

// The tile grid of one level: how many columns and rows of `tile_size`
// cover the level's original extent, and each tile's rectangle.
struct ContextTileGrid {
  int level = 0, tile_size = 256;
  int width = 0, height = 0;  // the level's original extent, in samples
  int columns() const { return (width + tile_size - 1) / tile_size; }
  int rows() const { return (height + tile_size - 1) / tile_size; }
  // Level samples [x, x + w) x [y, y + h) of tile (column, row), clipped to the extent.
  void rect(int column, int row, int* x, int* y, int* w, int* h) const;
  // The tiles meeting the level-sample rectangle [x0, x1) x [y0, y1)
  // (clipped to the level), row by row from the top-left.
  std::vector<ContextTile> covering(double x0, double y0, double x1, double y1) const;
};

ContextTileGrid context_tile_grid(const PartHeader& h, int level, int tile_size = 256);

// Tile `t` of `grid` of the store's part: float samples in the input's units,
// every channel. Throws IoError (the store's name and why).
Image reconstruct_context_tile(const StoreReader& store, int part, const ContextTileGrid& grid, const ContextTile& t);

}  // namespace lw
