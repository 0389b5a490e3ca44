// Contours from data: the iso-contour of a sampled 2D field by marching
// squares, so a segmented slice becomes a contour to tile. Samples sit at
// integer (x, y) = (column, row); the field is taken as below the level
// outside the grid, so every contour closes.
#pragma once
#include <vector>

#include "tiling/contour.h"

namespace lw::tiling {

// Every closed component of {value >= level}'s boundary, in pixel
// coordinates. Saddle cells are decided by the cell's mean. NaN counts as
// below the level.
std::vector<Contour> iso_contours(const float* values, int width, int height, double level);

// The component enclosing the largest area (counter-clockwise, consecutive
// duplicates removed), at height z. Throws std::invalid_argument when the
// level crosses nothing.
Contour largest_iso_contour(const float* values, int width, int height, double level, double z = 0);

}  // namespace lw::tiling
