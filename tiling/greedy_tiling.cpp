#include "tiling/greedy_tiling.h"

#include <cmath>
#include <stdexcept>
#include <vector>

namespace lw::tiling {
namespace {

double d2(const Point2& a, const Point2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

// Cumulative arc length from `start`, normalized to [0, 1] at a full turn.
std::vector<double> arc(const std::vector<Point2>& pts, int start) {
  const int n = static_cast<int>(pts.size());
  std::vector<double> s(n + 1, 0.0);
  for (int k = 0; k < n; ++k) s[k + 1] = s[k] + d2(pts[(start + k) % n], pts[(start + k + 1) % n]);
  for (double& v : s) v = s[n] > 0 ? v / s[n] : 0.0;
  return s;
}

}  // namespace

Band greedy_tiling(const Contour& p, const Contour& q, GreedyRule rule, TileCost cost) {
  const int m = static_cast<int>(p.points.size()), n = static_cast<int>(q.points.size());
  if (m < 3 || n < 3) throw std::invalid_argument("a contour needs at least 3 points");
  int k = 0;
  for (int j = 1; j < n; ++j)
    if (d2(p.points[0], q.points[j]) < d2(p.points[0], q.points[k])) k = j;
  const std::vector<double> sp = arc(p.points, 0), sq = arc(q.points, k);
  Band band;
  int i = 0, j = 0;  // steps taken on P and on Q
  while (i < m || j < n) {
    bool advance_p;
    if (i == m) advance_p = false;
    else if (j == n) advance_p = true;
    else if (rule == GreedyRule::kShorterDiagonal)
      advance_p = d2(p.points[(i + 1) % m], q.points[(k + j) % n]) <= d2(p.points[i % m], q.points[(k + j + 1) % n]);
    else
      advance_p = sp[i + 1] <= sq[j + 1];
    const BandTriangle t{i % m, (k + j) % n, advance_p};
    band.cost += triangle_cost(p, q, t, cost);
    band.triangles.push_back(t);
    (advance_p ? i : j)++;
  }
  return band;
}

}  // namespace lw::tiling
