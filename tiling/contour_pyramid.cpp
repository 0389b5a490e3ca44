#include "tiling/contour_pyramid.h"

#include <cstddef>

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

Contour contour_of(const ContourPyramid& py) {
  Contour c;
  c.z = py.z;
  c.points.reserve(py.x.size());
  for (std::size_t i = 0; i < py.x.size(); ++i) c.points.push_back({py.x[i], py.y[i]});
  return c;
}

}  // namespace lw::tiling
