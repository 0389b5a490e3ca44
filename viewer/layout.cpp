#include "viewer/layout.h"

#include <algorithm>
#include <cmath>

namespace lw::viewer {

PanelLayout panel_layout(float w, float h) {
  PanelLayout p;
  const float split = std::floor(w * 0.58f);
  // The close-ups get at least 62% of the height, and more on short windows
  // (the controls panel scrolls; the close-ups are what the user looks at).
  const float top = std::floor(h * (h < 820 ? 0.66f : 0.62f));
  p.context = {0, 0, split, h};
  p.closeups = {split, 0, w - split, top};
  p.controls = {split, top, w - split, h - top};
  return p;
}

CloseupGrid closeup_grid(int count, float width, float height, float label_height, float gap, float min_cell,
                         float max_cell) {
  CloseupGrid best{min_cell, 1};
  if (count <= 0) return {max_cell, 1};
  float best_cell = -1;
  for (int cols = 1; cols <= count; ++cols) {
    const int rows = (count + cols - 1) / cols;
    const float by_width = width / cols - gap;
    const float by_height = height / rows - gap - label_height;
    const float cell = std::floor(std::min({by_width, by_height, max_cell}));
    if (cell > best_cell) {
      best_cell = cell;
      best = {cell, cols};
    }
  }
  best.cell = std::max(best.cell, min_cell);
  return best;
}

}  // namespace lw::viewer
