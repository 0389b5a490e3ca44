#include "tiling/contour.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lw::tiling {

double signed_area(const std::vector<Point2>& pts) {
  double a = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    const Point2& u = pts[i];
    const Point2& v = pts[(i + 1) % pts.size()];
    a += u.x * v.y - v.x * u.y;
  }
  return a / 2;
}

void make_counter_clockwise(Contour* c) {
  if (signed_area(c->points) < 0) std::reverse(c->points.begin(), c->points.end());
}

void normalize_contour(Contour* c) {
  std::vector<Point2>& pts = c->points;
  const auto same = [](const Point2& a, const Point2& b) { return a.x == b.x && a.y == b.y; };
  pts.erase(std::unique(pts.begin(), pts.end(), same), pts.end());
  while (pts.size() > 1 && same(pts.front(), pts.back())) pts.pop_back();
  if (pts.size() < 3) throw std::invalid_argument("a contour needs at least 3 distinct points");
  make_counter_clockwise(c);
  const auto first = std::min_element(pts.begin(), pts.end(), [](const Point2& a, const Point2& b) {
    return a.x < b.x || (a.x == b.x && a.y < b.y);
  });
  std::rotate(pts.begin(), first, pts.end());
}

namespace {
Point3 at(const Contour& c, int i) {
  const int n = static_cast<int>(c.points.size());
  const Point2& p = c.points[((i % n) + n) % n];
  return {p.x, p.y, c.z};
}
double dist(const Point3& a, const Point3& b) { return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z)); }
}  // namespace

double triangle_cost(const Point3& a, const Point3& b, const Point3& c, bool advance_p, TileCost cost) {
  if (cost == TileCost::kSpanLength) return advance_p ? dist(c, b) : dist(a, c);  // the new span
  const Point3 u = {b.x - a.x, b.y - a.y, b.z - a.z}, v = {c.x - a.x, c.y - a.y, c.z - a.z};
  const double cx = u.y * v.z - u.z * v.y, cy = u.z * v.x - u.x * v.z, cz = u.x * v.y - u.y * v.x;
  return 0.5 * std::sqrt(cx * cx + cy * cy + cz * cz);
}

double triangle_cost(const Contour& p, const Contour& q, const BandTriangle& t, TileCost cost) {
  return triangle_cost(at(p, t.p), at(q, t.q), t.advance_p ? at(p, t.p + 1) : at(q, t.q + 1), t.advance_p, cost);
}

bool is_valid_band(const Band& band, int m, int n) {
  if (static_cast<int>(band.triangles.size()) != m + n) return false;
  std::vector<int> p_used(m, 0), q_used(n, 0);
  for (size_t k = 0; k < band.triangles.size(); ++k) {
    const BandTriangle& t = band.triangles[k];
    // Consecutive triangles share a span: each starts where the last ended.
    const BandTriangle& next = band.triangles[(k + 1) % band.triangles.size()];
    const int np = t.advance_p ? (t.p + 1) % m : t.p, nq = t.advance_p ? t.q : (t.q + 1) % n;
    if (next.p != np || next.q != nq) return false;
    (t.advance_p ? p_used[t.p] : q_used[t.q])++;
  }
  return std::all_of(p_used.begin(), p_used.end(), [](int u) { return u == 1; }) &&
         std::all_of(q_used.begin(), q_used.end(), [](int u) { return u == 1; });
}

}  // namespace lw::tiling
