// Resampling a contour to 2^k vertices (Meyers section 3.1): the longest
// edge is bisected, again and again, from a priority queue of edge lengths.
// Original vertices stay where they are, in order.
#pragma once
#include "tiling/contour.h"

namespace lw::tiling {

// The smallest power of two >= n.
int next_power_of_two(int n);

// `c` with `target` vertices (default: next_power_of_two of its count);
// target must be >= the current count. Throws std::invalid_argument.
Contour resample_to(const Contour& c, int target = 0);

}  // namespace lw::tiling
