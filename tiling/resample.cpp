#include "tiling/resample.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <stdexcept>
#include <tuple>

namespace lw::tiling {

int next_power_of_two(int n) {
  int p = 1;
  while (p < n) p *= 2;
  return p;
}

Contour resample_to(const Contour& c, int target) {
  const int n = static_cast<int>(c.points.size());
  if (n < 3) throw std::invalid_argument("a contour needs at least 3 points");
  if (target == 0) target = next_power_of_two(n);
  if (target < n) throw std::invalid_argument("resampling cannot remove vertices");
  // Segments (length, edge, t0, t1) of the current polygon, longest first;
  // bisecting one adds one vertex at parameter (t0 + t1) / 2 of its edge.
  using Segment = std::tuple<double, int, double, double>;
  std::priority_queue<Segment> queue;
  std::vector<std::vector<double>> cuts(n);
  for (int e = 0; e < n; ++e) {
    const Point2& a = c.points[e];
    const Point2& b = c.points[(e + 1) % n];
    queue.push({std::hypot(b.x - a.x, b.y - a.y), e, 0.0, 1.0});
  }
  for (int added = 0; added < target - n; ++added) {
    const auto [len, e, t0, t1] = queue.top();
    queue.pop();
    const double mid = (t0 + t1) / 2;
    cuts[e].push_back(mid);
    queue.push({len / 2, e, t0, mid});
    queue.push({len / 2, e, mid, t1});
  }
  Contour out;
  out.z = c.z;
  for (int e = 0; e < n; ++e) {
    const Point2& a = c.points[e];
    const Point2& b = c.points[(e + 1) % n];
    out.points.push_back(a);
    std::sort(cuts[e].begin(), cuts[e].end());
    for (double t : cuts[e]) out.points.push_back({a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t});
  }
  return out;
}

}  // namespace lw::tiling
