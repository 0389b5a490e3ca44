#include "viewer/window_ops.h"

#include <gtest/gtest.h>

namespace lw::viewer {
namespace {

const ContextExtent kImage{100, 80, 3};

TEST(WindowOps, AddCentresOnTheClickAndStaysInside) {
  Windows w;
  EXPECT_EQ(add_window(w, {50, 40}, kImage), 0);
  EXPECT_EQ(w[0].x, 50 - 16);
  EXPECT_EQ(w[0].y, 40 - 16);
  EXPECT_EQ(w[0].levels_up, 2);
  EXPECT_EQ(add_window(w, {99, 79}, kImage), 1);  // near the corner: clamped
  EXPECT_EQ(w[1].x, 100 - 32);
  EXPECT_EQ(w[1].y, 80 - 32);
  EXPECT_EQ(add_window(w, {100, 10}, kImage), -1);  // outside
  EXPECT_EQ(add_window(w, {5, 5}, ContextExtent{20, 80, 3}), -1);  // image narrower than a window
  EXPECT_EQ(w.size(), 2u);
  EXPECT_EQ(add_window(w, {5, 5}, ContextExtent{100, 80, 1}), 2);
  EXPECT_EQ(w[2].levels_up, 1);  // r <= d
}

TEST(WindowOps, HitTestFindsTheTopmost) {
  Windows w = {{0, 0, 1}, {10, 10, 1}};
  EXPECT_EQ(window_at(w, {15, 15}), 1);
  EXPECT_EQ(window_at(w, {5, 5}), 0);
  EXPECT_EQ(window_at(w, {41.5f, 41.5f}), 1);
  EXPECT_EQ(window_at(w, {42, 20}), -1);  // [10, 42) wide
}

TEST(WindowOps, DragStopsAtTheEdge) {
  Windows w = {{10, 10, 1}, {40, 20, 1}};
  drag_window(w, 0, 500, -50, false, kImage);
  EXPECT_EQ(w[0].x, 68);
  EXPECT_EQ(w[0].y, 0);
  EXPECT_EQ(w[1].x, 40);  // unlinked: the other stays
}

TEST(WindowOps, LinkedDragKeepsTheGroupsShape) {
  Windows w = {{10, 10, 1}, {40, 20, 1}};
  drag_window(w, 0, 15, 12, true, kImage);
  EXPECT_EQ(w[0].x, 15);
  EXPECT_EQ(w[1].x, 45);
  EXPECT_EQ(w[1].y, 22);
  // Far right: window 1 reaches the edge first, window 0 stops with it.
  drag_window(w, 0, 90, 12, true, kImage);
  EXPECT_EQ(w[1].x, 68);
  EXPECT_EQ(w[0].x, 68 - 30);
  EXPECT_EQ(w[1].y - w[0].y, 10);
}

TEST(WindowOps, RemoveKeepsTheSelectionOnTheSameWindow) {
  Windows w = {{1, 0, 1}, {2, 0, 1}, {3, 0, 1}};
  int selected = 2;
  remove_window(w, 0, selected);
  EXPECT_EQ(selected, 1);
  EXPECT_EQ(w[selected].x, 3);
  remove_window(w, 1, selected);
  EXPECT_EQ(selected, -1);
  ASSERT_EQ(w.size(), 1u);
  remove_window(w, 5, selected);  // out of range: nothing
  EXPECT_EQ(w.size(), 1u);
}

TEST(WindowOps, LevelChangeKeepsTheCentreAtLevelZero) {
  Windows w = {{20, 30, 2}};
  rescale_windows(w, 3, 2);  // centre (36, 46) at level 3 = (72, 92) at level 2
  EXPECT_EQ(w[0].x, 72 - 16);
  EXPECT_EQ(w[0].y, 92 - 16);
  rescale_windows(w, 2, 3);
  EXPECT_EQ(w[0].x, 20);
  EXPECT_EQ(w[0].y, 30);
  clamp_windows(w, ContextExtent{100, 80, 1});
  EXPECT_EQ(w[0].levels_up, 1);
}

}  // namespace
}  // namespace lw::viewer
