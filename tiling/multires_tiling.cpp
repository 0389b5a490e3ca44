#include "tiling/multires_tiling.h"

#include <deque>
#include <utility>
#include <vector>

#include "tiling/contour_pyramid.h"

namespace lw::tiling {
namespace {

// One synthesis level on the contour; the band's indices on that side double.
void refine(ContourPyramid* py, const ContourFilters& f, bool is_p, Band* band) {
  std::vector<double> fx, fy;
  contour_synthesize(f, py->x, py->dx.back(), &fx);
  contour_synthesize(f, py->y, py->dy.back(), &fy);
  py->dx.pop_back();
  py->dy.pop_back();
  py->x.swap(fx);
  py->y.swap(fy);
  std::vector<BandTriangle> out;
  out.reserve(band->triangles.size() * 2);
  for (const BandTriangle& t : band->triangles) {
    if (is_p) {
      if (t.advance_p) {  // edge (P_i, P_i+1) splits at the new P_2i+1, joined to Q_q
        out.push_back({2 * t.p, t.q, true});
        out.push_back({2 * t.p + 1, t.q, true});
      } else {
        out.push_back({2 * t.p, t.q, false});
      }
    } else {
      if (!t.advance_p) {
        out.push_back({t.p, 2 * t.q, false});
        out.push_back({t.p, 2 * t.q + 1, false});
      } else {
        out.push_back({t.p, 2 * t.q, true});
      }
    }
  }
  band->triangles.swap(out);
}

// Section 3.3: swap spans while that lowers the cost, from a list of suspects.
// Position t is the span between triangles t and t+1 (the band's start span
// stays where it is).
long long optimize_locally(const Contour& p, const Contour& q, TileCost cost, Band* band) {
  const int m = static_cast<int>(p.points.size()), n = static_cast<int>(q.points.size());
  std::vector<BandTriangle>& tri = band->triangles;
  const int size = static_cast<int>(tri.size());
  std::deque<int> suspects;
  std::vector<char> queued(size, 0);
  for (int t = 0; t + 1 < size; ++t) {
    suspects.push_back(t);
    queued[t] = 1;
  }
  long long examined = 0;
  while (!suspects.empty()) {
    const int t = suspects.front();
    suspects.pop_front();
    queued[t] = 0;
    ++examined;
    const BandTriangle a = tri[t], b = tri[t + 1];
    if (a.advance_p == b.advance_p) continue;  // a straight run: no quadrilateral to flip
    const BandTriangle na{a.p, a.q, !a.advance_p};
    const BandTriangle nb{na.advance_p ? (a.p + 1) % m : a.p, na.advance_p ? a.q : (a.q + 1) % n, a.advance_p};
    const double before = triangle_cost(p, q, a, cost) + triangle_cost(p, q, b, cost);
    const double after = triangle_cost(p, q, na, cost) + triangle_cost(p, q, nb, cost);
    if (after >= before - 1e-12 * (before + 1e-300)) continue;
    tri[t] = na;
    tri[t + 1] = nb;
    for (int u : {t - 1, t + 1})
      if (u >= 0 && u + 1 < size && !queued[u]) {
        suspects.push_back(u);
        queued[u] = 1;
      }
  }
  band->cost = 0;
  for (const BandTriangle& t : tri) band->cost += triangle_cost(p, q, t, cost);
  return examined;
}

}  // namespace

MultiresResult filter_bank_tiling(const Contour& p, const Contour& q, const MultiresOptions& o) {
  const ContourFilters f = contour_filters(o.alpha_terms);
  MultiresStart start = start_multires(p, q, f, o.base, o.cost);
  ContourPyramid& pp = start.p;
  ContourPyramid& pq = start.q;
  MultiresResult r;
  r.base_p = static_cast<int>(pp.x.size());
  r.base_q = static_cast<int>(pq.x.size());
  r.band = std::move(start.base);
  // Both contours finish at the last step: the one with fewer levels waits.
  const int lp = static_cast<int>(pp.dx.size()), lq = static_cast<int>(pq.dx.size()), steps = std::max(lp, lq);
  for (int s = 1; s <= steps; ++s) {
    if (s > steps - lp) refine(&pp, f, true, &r.band);
    if (s > steps - lq) refine(&pq, f, false, &r.band);
    r.edges_examined += optimize_locally(contour_of(pp), contour_of(pq), o.cost, &r.band);
  }
  r.p = contour_of(pp);
  r.q = contour_of(pq);
  if (steps == 0) {
    r.band.cost = 0;
    for (const BandTriangle& t : r.band.triangles) r.band.cost += triangle_cost(r.p, r.q, t, o.cost);
  }
  return r;
}

}  // namespace lw::tiling
