#include "pipeline/context_tiles.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "io/image_io.h"
#include "pipeline/reconstruct.h"
#include "pipeline/store_build.h"
#include "tests/io/io_test_util.h"
#include "tests/test_util.h"

namespace lw {
namespace {

// The tiles of a level, pieced together, are that level (reconstruct_level)
// sample for sample, for random sizes, tile sizes and levels, of a compact
// (integer transform: bit-identical) and a float OpenEXR store.
TEST(ContextTiles, TilesPieceTogetherTheLevel) {
  const std::string dir = test::temp_dir("context_tiles");
  std::mt19937 rng(7);
  for (const char* ext : {".lws", ".exr"}) {
    for (int round = 0; round < 3; ++round) {
      const int w = 40 + static_cast<int>(rng() % 150), h = 30 + static_cast<int>(rng() % 150);
      const int channels = (round == 1) ? 3 : 1;
      const std::vector<std::string> names = channels == 1 ? std::vector<std::string>{"Y"} : std::vector<std::string>{"R", "G", "B"};
      const std::string input = dir + "/in" + std::to_string(round) + ".png";
      write_image(input, test::noise_image(w, h, names, PixelType::kUInt8, rng()), PixelType::kUInt8);
      const std::string store_path = dir + "/s" + std::to_string(round) + ext;
      StoreBuildOptions o;
      o.build.levels = 3;
      build_store(*open_slices({input}), store_path, o);
      const auto store = open_store(store_path);
      for (int level = 0; level <= 3; ++level) {
        const Image want = reconstruct_level(*store, 0, level);
        const int tile = 8 + static_cast<int>(rng() % 40);
        const ContextTileGrid grid = context_tile_grid(store->header(0), level, tile);
        ASSERT_EQ(grid.width, want.width);
        ASSERT_EQ(grid.height, want.height);
        const std::vector<ContextTile> all = grid.covering(0, 0, grid.width, grid.height);
        ASSERT_EQ(static_cast<int>(all.size()), grid.columns() * grid.rows());
        for (const ContextTile& t : all) {
          int x, y, tw, th;
          grid.rect(t.column, t.row, &x, &y, &tw, &th);
          const Image got = reconstruct_context_tile(*store, 0, grid, t);
          ASSERT_EQ(got.width, tw);
          ASSERT_EQ(got.height, th);
          ASSERT_EQ(got.channels(), want.channels());
          for (int c = 0; c < got.channels(); ++c)
            for (int yy = 0; yy < th; ++yy)
              for (int xx = 0; xx < tw; ++xx) {
                const float a = got.plane(c)[static_cast<size_t>(yy) * tw + xx];
                const float b = want.plane(c)[static_cast<size_t>(y + yy) * want.width + x + xx];
                if (std::string(ext) == ".lws") ASSERT_EQ(a, b) << ext << " level " << level << " tile " << t.column << "," << t.row;
                else ASSERT_NEAR(a, b, 1e-3f * (1 + std::fabs(b))) << ext << " level " << level;
              }
        }
      }
    }
  }
}

// covering() gives exactly the tiles a rectangle meets, clipped to the level.
TEST(ContextTiles, CoveringIsTheTilesARectangleMeets) {
  ContextTileGrid g;
  g.tile_size = 256;
  g.width = 1000;
  g.height = 600;
  EXPECT_EQ(g.columns(), 4);
  EXPECT_EQ(g.rows(), 3);
  std::mt19937 rng(3);
  for (int i = 0; i < 200; ++i) {
    const double x0 = static_cast<double>(rng() % 1400) - 200, y0 = static_cast<double>(rng() % 900) - 200;
    const double x1 = x0 + 1 + rng() % 700, y1 = y0 + 1 + rng() % 500;
    std::vector<ContextTile> want;
    for (int r = 0; r < g.rows(); ++r)
      for (int c = 0; c < g.columns(); ++c) {
        int x, y, w, h;
        g.rect(c, r, &x, &y, &w, &h);
        if (x < x1 && x0 < x + w && y < y1 && y0 < y + h) want.push_back({0, c, r});
      }
    const std::vector<ContextTile> got = g.covering(x0, y0, x1, y1);
    ASSERT_EQ(got.size(), want.size()) << x0 << "," << y0 << " " << x1 << "," << y1;
    for (size_t k = 0; k < got.size(); ++k) {
      EXPECT_EQ(got[k].column, want[k].column);
      EXPECT_EQ(got[k].row, want[k].row);
    }
  }
}

}  // namespace
}  // namespace lw
