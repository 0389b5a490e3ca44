#include "viewer/layout.h"

#include <gtest/gtest.h>

namespace lw::viewer {
namespace {

TEST(Layout, PanelsTileTheWindowWithoutOverlap) {
  for (const auto& [w, h] : {std::pair{1024.f, 700.f}, {1400.f, 900.f}, {1600.f, 900.f}, {3840.f, 2160.f}}) {
    const PanelLayout p = panel_layout(w, h);
    const Rect window{0, 0, w, h};
    for (const Rect& r : {p.context, p.closeups, p.controls}) EXPECT_TRUE(window.contains(r));
    EXPECT_FALSE(p.context.overlaps(p.closeups));
    EXPECT_FALSE(p.context.overlaps(p.controls));
    EXPECT_FALSE(p.closeups.overlaps(p.controls));
    EXPECT_FLOAT_EQ(p.context.width * p.context.height + p.closeups.width * p.closeups.height +
                        p.controls.width * p.controls.height,
                    w * h);
  }
}

TEST(Layout, CloseupGridFitsEveryCell) {
  for (int n = 1; n <= 9; ++n)
    for (const auto& [w, h] : {std::pair{400.f, 430.f}, {580.f, 550.f}, {1000.f, 300.f}}) {
      const CloseupGrid g = closeup_grid(n, w, h, 24, 10, 1);
      const int rows = (n + g.columns - 1) / g.columns;
      EXPECT_LE(g.columns * (g.cell + 10), w + 1e-3) << n;
      EXPECT_LE(rows * (g.cell + 10 + 24), h + 1e-3) << n;
      EXPECT_LE(g.cell, 256.f);
      // One pixel more fits no grid (this one is the largest).
      const float c = g.cell + 1;
      for (int cols = 1; cols <= n; ++cols) {
        const int r = (n + cols - 1) / cols;
        EXPECT_TRUE(cols * (c + 10) > w + 1e-3 || r * (c + 10 + 24) > h + 1e-3 || c > 256) << n << " " << cols;
      }
    }
  EXPECT_EQ(closeup_grid(3, 580, 550, 24, 10).columns, 2);  // 2 x 2 beats 3 x 1 and 1 x 3 here
  EXPECT_FLOAT_EQ(closeup_grid(50, 300, 300, 24, 10).cell, 48.f);  // too many: min size, the panel scrolls
}

}  // namespace
}  // namespace lw::viewer
