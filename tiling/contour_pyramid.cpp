#include "tiling/contour_pyramid.h"

#include <cstddef>
#include <stdexcept>

#include "tiling/optimal_tiling.h"
#include "tiling/resample.h"

namespace lw::tiling {

ContourPyramid decompose_contour(const Contour& c, const ContourFilters& f, int base) {
  ContourPyramid py;
  py.z = c.z;
  for (const Point2& pt : c.points) {
    py.x.push_back(pt.x);
    py.y.push_back(pt.y);
  }
  while (static_cast<int>(py.x.size()) > base) {
    std::vector<double> cx, cy, ddx, ddy;
    contour_analyze(f, py.x, &cx, &ddx);
    contour_analyze(f, py.y, &cy, &ddy);
    py.dx.push_back(std::move(ddx));
    py.dy.push_back(std::move(ddy));
    py.x.swap(cx);
    py.y.swap(cy);
  }
  return py;
}

MultiresStart start_multires(const Contour& p_in, const Contour& q_in, const ContourFilters& f, int base, TileCost cost) {
  if (p_in.points.size() < 3 || q_in.points.size() < 3) throw std::invalid_argument("a contour needs at least 3 points");
  if (base < 4) throw std::invalid_argument("the base-case size must be at least 4");
  Contour p = p_in, q = q_in;
  normalize_contour(&p);
  normalize_contour(&q);
  MultiresStart s;
  s.p = decompose_contour(resample_to(p), f, base);
  s.q = decompose_contour(resample_to(q), f, base);
  s.base = optimal_tiling(contour_of(s.p), contour_of(s.q), cost);
  return s;
}

Contour contour_of(const ContourPyramid& py) {
  Contour c;
  c.z = py.z;
  c.points.reserve(py.x.size());
  for (std::size_t i = 0; i < py.x.size(); ++i) c.points.push_back({py.x[i], py.y[i]});
  return c;
}

}  // namespace lw::tiling
