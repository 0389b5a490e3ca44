// End caps for a tiled stack: a simple polygon triangulated by ear clipping,
// so the first and last contours close the surface.
#pragma once
#include <array>
#include <vector>

#include "tiling/contour.h"

namespace lw::tiling {

// Triangles (indices into `points`, counter-clockwise) covering the simple
// polygon `points` (counter-clockwise, no repeated points): n - 2 of them.
// O(n r) for r reflex vertices.
std::vector<std::array<int, 3>> triangulate_polygon(const std::vector<Point2>& points);

}  // namespace lw::tiling
