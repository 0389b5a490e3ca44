#include "viewer/window_ops.h"

#include <algorithm>
#include <climits>
#include <cmath>

namespace lw::viewer {

void clamp_windows(Windows& ws, const ContextExtent& c) {
  for (QueryWindow& w : ws) {
    w.x = std::clamp(w.x, 0, std::max(0, c.width - kWindowSize));
    w.y = std::clamp(w.y, 0, std::max(0, c.height - kWindowSize));
    w.levels_up = std::clamp(w.levels_up, 0, c.level);
  }
}

int window_at(const Windows& ws, glm::vec2 s) {
  for (int i = static_cast<int>(ws.size()) - 1; i >= 0; --i) {
    const QueryWindow& w = ws[i];
    if (s.x >= w.x && s.x < w.x + kWindowSize && s.y >= w.y && s.y < w.y + kWindowSize) return i;
  }
  return -1;
}

int add_window(Windows& ws, glm::vec2 s, const ContextExtent& c) {
  if (!c.holds_a_window() || s.x < 0 || s.y < 0 || s.x >= c.width || s.y >= c.height) return -1;
  QueryWindow w;
  w.x = static_cast<int>(std::floor(s.x)) - kWindowSize / 2;
  w.y = static_cast<int>(std::floor(s.y)) - kWindowSize / 2;
  w.levels_up = std::min(2, c.level);
  ws.push_back(w);
  clamp_windows(ws, c);
  return static_cast<int>(ws.size()) - 1;
}

void drag_window(Windows& ws, int i, int x, int y, bool linked, const ContextExtent& c) {
  if (i < 0 || i >= static_cast<int>(ws.size())) return;
  if (!linked) {
    ws[i].x = x;
    ws[i].y = y;
    clamp_windows(ws, c);
    return;
  }
  // The offset every window can take and stay inside the image.
  int dx = x - ws[i].x, dy = y - ws[i].y;
  const int max_x = std::max(0, c.width - kWindowSize), max_y = std::max(0, c.height - kWindowSize);
  for (const QueryWindow& w : ws) {
    dx = std::clamp(dx, -w.x, max_x - w.x);
    dy = std::clamp(dy, -w.y, max_y - w.y);
  }
  for (QueryWindow& w : ws) {
    w.x += dx;
    w.y += dy;
  }
  clamp_windows(ws, c);
}

void remove_window(Windows& ws, int i, int& selected) {
  if (i < 0 || i >= static_cast<int>(ws.size())) return;
  ws.erase(ws.begin() + i);
  if (selected == i) selected = -1;
  else if (selected > i) --selected;
}

void rescale_windows(Windows& ws, int from, int to) {
  for (QueryWindow& w : ws) {
    const double cx = (w.x + kWindowSize / 2.0) * std::ldexp(1.0, from);
    const double cy = (w.y + kWindowSize / 2.0) * std::ldexp(1.0, from);
    w.x = static_cast<int>(std::lround(cx / std::ldexp(1.0, to) - kWindowSize / 2.0));
    w.y = static_cast<int>(std::lround(cy / std::ldexp(1.0, to) - kWindowSize / 2.0));
  }
}

}  // namespace lw::viewer
