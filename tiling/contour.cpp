#include "tiling/contour.h"

#include <algorithm>
#include <cmath>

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

namespace {
std::array<double, 3> at(const Contour& c, int i) {
  const int n = static_cast<int>(c.points.size());
  const Point2& p = c.points[((i % n) + n) % n];
  return {p.x, p.y, c.z};
}
double dist(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}
}  // namespace

double triangle_cost(const Contour& p, const Contour& q, const BandTriangle& t, TileCost cost) {
  const auto a = at(p, t.p), b = at(q, t.q);
  const auto c = t.advance_p ? at(p, t.p + 1) : at(q, t.q + 1);
  if (cost == TileCost::kSpanLength) return t.advance_p ? dist(c, b) : dist(a, c);  // the new span
  const std::array<double, 3> u = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double cx = u[1] * v[2] - u[2] * v[1], cy = u[2] * v[0] - u[0] * v[2], cz = u[0] * v[1] - u[1] * v[0];
  return 0.5 * std::sqrt(cx * cx + cy * cy + cz * cz);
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
