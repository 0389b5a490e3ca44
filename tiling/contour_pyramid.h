// A contour's filter-bank pyramid (Meyers section 3.1): the base-case
// coordinates and every level's wavelet coefficients, shared by the
// filter-bank and single-wavelet reconstructions.
#pragma once
#include <vector>

#include "tiling/contour.h"
#include "tiling/contour_wavelets.h"

namespace lw::tiling {

struct ContourPyramid {
  std::vector<double> x, y;                 // base-case coordinates (after decompose)
  std::vector<std::vector<double>> dx, dy;  // details, finest level first
  double z = 0;
};

// Analyses `c` (a power-of-two vertex count) until at most `base` vertices remain.
ContourPyramid decompose_contour(const Contour& c, const ContourFilters& f, int base);

// The pyramid's current coordinates as a contour.
Contour contour_of(const ContourPyramid& py);

}  // namespace lw::tiling
