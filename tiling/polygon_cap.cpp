#include "tiling/polygon_cap.h"

#include <vector>

namespace lw::tiling {
namespace {

double cross(const Point2& o, const Point2& a, const Point2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

bool inside_or_on(const Point2& p, const Point2& a, const Point2& b, const Point2& c) {
  return cross(a, b, p) >= 0 && cross(b, c, p) >= 0 && cross(c, a, p) >= 0;
}

}  // namespace

std::vector<std::array<int, 3>> triangulate_polygon(const std::vector<Point2>& pts) {
  const int n = static_cast<int>(pts.size());
  std::vector<std::array<int, 3>> out;
  if (n < 3) return out;
  std::vector<int> prev(n), next(n);
  for (int i = 0; i < n; ++i) {
    prev[i] = (i + n - 1) % n;
    next[i] = (i + 1) % n;
  }
  std::vector<char> removed(n, 0);
  const auto reflex = [&](int i) { return cross(pts[prev[i]], pts[i], pts[next[i]]) <= 0; };
  std::vector<int> reflexes;  // candidates that may block an ear (only reflex vertices can)
  for (int i = 0; i < n; ++i)
    if (reflex(i)) reflexes.push_back(i);
  const auto is_ear = [&](int i) {
    if (reflex(i)) return false;
    const int a = prev[i], c = next[i];
    for (int r : reflexes)
      if (!removed[r] && r != a && r != i && r != c && reflex(r) && inside_or_on(pts[r], pts[a], pts[i], pts[c]))
        return false;
    return true;
  };
  int remaining = n, i = 0, since_ear = 0;
  const auto clip = [&] {
    out.push_back({prev[i], i, next[i]});
    removed[i] = 1;
    next[prev[i]] = next[i];
    prev[next[i]] = prev[i];
    --remaining;
    i = prev[i];
    since_ear = 0;
  };
  while (remaining > 3) {
    if (is_ear(i)) {
      clip();
    } else {
      i = next[i];
      // A full turn without an ear: the polygon is degenerate here (collinear
      // or touching); clip anyway so the cap still closes.
      if (++since_ear > remaining) clip();
    }
  }
  out.push_back({prev[i], i, next[i]});
  return out;
}

}  // namespace lw::tiling
