#include "tiling/optimal_tiling.h"

#include <algorithm>
#include <limits>
#include <tuple>
#include <stdexcept>
#include <vector>

namespace lw::tiling {
namespace {

// A monotone path in the unrolled grid: row i spans columns [lo[i], hi[i]]
// (column j stands for Q_(j mod n)).
struct Path {
  std::vector<int> lo, hi;
  Band band;
};

// The cheapest path from (0, k) to (m, k + n) staying inside columns
// [left[i], right[i]] of each row.
Path shortest_path(const Contour& p, const Contour& q, TileCost cost, int k, const std::vector<int>& left,
                   const std::vector<int>& right) {
  const int m = static_cast<int>(p.points.size()), n = static_cast<int>(q.points.size());
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> d(m + 1);
  std::vector<std::vector<char>> from_row(m + 1);  // 1: reached by advancing P (from row i-1)
  for (int i = 0; i <= m; ++i) {
    const int l = left[i], r = right[i];
    d[i].assign(r - l + 1, inf);
    from_row[i].assign(r - l + 1, 0);
    for (int j = l; j <= r; ++j) {
      double best = (i == 0 && j == k) ? 0.0 : inf;
      char up = 0;
      if (i > 0 && j >= left[i - 1] && j <= right[i - 1]) {
        const double c = d[i - 1][j - left[i - 1]] + triangle_cost(p, q, {i - 1, j % n, true}, cost);
        if (c < best) best = c, up = 1;
      }
      if (j > l) {
        const double c = d[i][j - 1 - l] + triangle_cost(p, q, {i % m, (j - 1) % n, false}, cost);
        if (c < best) best = c, up = 0;
      }
      d[i][j - l] = best;
      from_row[i][j - l] = up;
    }
  }
  Path path;
  path.lo.assign(m + 1, std::numeric_limits<int>::max());
  path.hi.assign(m + 1, std::numeric_limits<int>::min());
  int i = m, j = k + n;
  if (j < left[m] || j > right[m] || d[m][j - left[m]] == inf) throw std::logic_error("no tiling path inside the bounds");
  path.band.cost = d[m][j - left[m]];
  std::vector<BandTriangle> tris;
  for (;;) {
    path.lo[i] = std::min(path.lo[i], j);
    path.hi[i] = std::max(path.hi[i], j);
    if (i == 0 && j == k) break;
    if (from_row[i][j - left[i]]) {
      tris.push_back({i - 1, j % n, true});
      --i;
    } else {
      tris.push_back({i % m, (j - 1) % n, false});
      --j;
    }
  }
  std::reverse(tris.begin(), tris.end());
  path.band.triangles = std::move(tris);
  return path;
}

void check(const Contour& p, const Contour& q) {
  if (p.points.size() < 3 || q.points.size() < 3) throw std::invalid_argument("a contour needs at least 3 points");
}

}  // namespace

Band optimal_tiling_brute_force(const Contour& p, const Contour& q, TileCost cost) {
  check(p, q);
  const int m = static_cast<int>(p.points.size()), n = static_cast<int>(q.points.size());
  Band best;
  best.cost = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) {
    const Path path = shortest_path(p, q, cost, k, std::vector<int>(m + 1, k), std::vector<int>(m + 1, k + n));
    if (path.band.cost < best.cost) best = path.band;
  }
  return best;
}

Band optimal_tiling(const Contour& p, const Contour& q, TileCost cost) {
  check(p, q);
  const int m = static_cast<int>(p.points.size()), n = static_cast<int>(q.points.size());
  Path first = shortest_path(p, q, cost, 0, std::vector<int>(m + 1, 0), std::vector<int>(m + 1, n));
  Path last = first;  // start n is start 0 shifted by one turn of Q
  for (int i = 0; i <= m; ++i) {
    last.lo[i] += n;
    last.hi[i] += n;
  }
  Band best = first.band;
  // Starts strictly between two known paths: confine, recurse.
  std::vector<std::tuple<int, int, Path, Path>> todo;
  todo.emplace_back(0, n, first, last);
  while (!todo.empty()) {
    auto [lo, hi, a, b] = std::move(todo.back());
    todo.pop_back();
    if (hi - lo <= 1) continue;
    const int mid = (lo + hi) / 2;
    std::vector<int> left(m + 1), right(m + 1);
    for (int i = 0; i <= m; ++i) {
      left[i] = std::max(a.lo[i], mid);
      right[i] = std::min(b.hi[i], mid + n);
    }
    Path path = shortest_path(p, q, cost, mid, left, right);
    if (path.band.cost < best.cost) best = path.band;
    todo.emplace_back(lo, mid, a, path);
    todo.emplace_back(mid, hi, path, b);
  }
  return best;
}

}  // namespace lw::tiling
