// Where the panels go and how big the close-ups are, from the window size
// alone (no GL, no ImGui), so that a test can check that nothing covers a
// close-up at any size. Screen pixels, y down.
#pragma once
#include <string>
#include <vector>

namespace lw::viewer {

struct Rect {
  float x = 0, y = 0, width = 0, height = 0;
  float right() const { return x + width; }
  float bottom() const { return y + height; }
  bool overlaps(const Rect& o) const { return x < o.right() && o.x < right() && y < o.bottom() && o.y < bottom(); }
  bool contains(const Rect& o) const { return o.x >= x && o.y >= y && o.right() <= right() && o.bottom() <= bottom(); }
};

// The three fixed panels: the context on the left, the close-ups and the
// controls one above the other on the right; they tile the window.
struct PanelLayout {
  Rect context, closeups, controls;
};
PanelLayout panel_layout(float window_width, float window_height);

// Close-ups of one on-screen size in a grid: the largest cell (at most
// `max_cell`) with which `count` cells, each with `label_height` below it
// and `gap` around it, fit in `width` x `height`; at least `min_cell` (then
// the panel scrolls).
struct CloseupGrid {
  float cell = 0;
  int columns = 1;
};
CloseupGrid closeup_grid(int count, float width, float height, float label_height, float gap, float min_cell = 48,
                         float max_cell = 256);

}  // namespace lw::viewer
