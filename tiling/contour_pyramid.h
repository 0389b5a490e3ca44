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

// The start both multiresolution methods share (sections 3.1, 3.4): the
// contours normalized and resampled to 2^k vertices, decomposed down to the
// base size, and the optimal band between the base cases. Throws
// std::invalid_argument for contours under 3 points or a base under 4.
struct MultiresStart {
  ContourPyramid p, q;
  Band base;
};
MultiresStart start_multires(const Contour& p, const Contour& q, const ContourFilters& f, int base, TileCost cost);

// Analyses `c` (a power-of-two vertex count) until at most `base` vertices remain.
ContourPyramid decompose_contour(const Contour& c, const ContourFilters& f, int base);

// The pyramid's current coordinates as a contour.
Contour contour_of(const ContourPyramid& py);

}  // namespace lw::tiling
