#include "viewer/context_levels.h"

#include <gtest/gtest.h>

namespace lw::viewer {
namespace {

PartHeader square(int side, int levels) {
  PartHeader h;
  h.levels = levels;
  h.original_width = h.original_height = side;
  h.padded_width = h.padded_height = side;
  return h;
}

// The 32768x32768 store in an ~800x880 panel opens at level 5 (1024x1024),
// not 2 (8192x8192); a small image keeps level 2, the finest that leaves
// close-ups levels to zoom into.
TEST(ContextLevels, DefaultIsTheFinestLevelThatFitsThePanel) {
  EXPECT_EQ(default_context_level(square(32768, 9), 900, 880), 5);
  EXPECT_EQ(default_context_level(square(256, 4), 900, 880), 2);
  EXPECT_EQ(default_context_level(square(256, 1), 900, 880), 1);
  EXPECT_EQ(default_context_level(square(4096, 8), 900, 880), 2);  // 1024x1024: 1.3x the panel
  EXPECT_EQ(default_context_level(square(8192, 8), 900, 880), 3);
  // Any size: the level fits (at most 2x the panel's pixels) and the next finer does not, above the floor.
  for (int side = 16; side <= 40000; side = side * 3 / 2 + 1) {
    const PartHeader h = square(side, 10);
    const int d = default_context_level(h, 700, 600);
    const LevelExtent e = original_extent(h, d);
    if (d > 2) {
      EXPECT_LE(static_cast<double>(e.width) * e.height, 2.0 * 700 * 600) << side;
      const LevelExtent finer = original_extent(h, d - 1);
      EXPECT_GT(static_cast<double>(finer.width) * finer.height, 2.0 * 700 * 600) << side;
    } else {
      EXPECT_EQ(d, 2) << side;
    }
  }
}

TEST(ContextLevels, OverviewIsSmallAndNeverFinerThanTheContext) {
  EXPECT_EQ(overview_level(square(32768, 9), 2), 6);  // 512x512
  EXPECT_EQ(overview_level(square(32768, 9), 7), 7);
  EXPECT_EQ(overview_level(square(256, 3), 2), 2);
  EXPECT_EQ(overview_level(square(1 << 20, 9), 0), 9);  // never past the coarsest level
}

TEST(ContextLevels, DrawLevelGivesAboutOneSamplePerScreenPixel) {
  EXPECT_EQ(draw_level(2, 3.f, 9), 2);   // magnified: the context level itself
  EXPECT_EQ(draw_level(2, 1.f, 9), 2);
  EXPECT_EQ(draw_level(2, 0.11f, 9), 5);  // 8192 samples in ~900 pixels: level 5's 1024
  EXPECT_EQ(draw_level(2, 0.5f, 9), 3);
  EXPECT_EQ(draw_level(2, 0.001f, 4), 4);  // at most the coarsest level
  for (float s = 0.002f; s < 1; s *= 1.3f) {
    const int l = draw_level(0, s, 20);
    EXPECT_LE(s * static_cast<float>(1 << l), 1.0001f) << s;  // a level-l sample is at most one screen pixel
    EXPECT_GT(s * static_cast<float>(1 << l), 0.4999f) << s;  // and more than half of one
  }
}

}  // namespace
}  // namespace lw::viewer
