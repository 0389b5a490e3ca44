// The optimizing algorithm of Fuchs, Kedem and Uselton (Meyers section 1, the
// exact reference and the multiresolution base case): the band of least
// total cost is a shortest path through the toroidal graph of spans. For
// each start span (P_0, Q_k) it is a monotone path in an (m+1) x (n+1)
// grid; optimal paths for different starts never cross, so after the path
// for k = 0 the others are found by divide and conquer over k, each confined
// between two paths already known: O(m n log n) instead of O(m n^2).
#pragma once
#include "tiling/contour.h"

namespace lw::tiling {

Band optimal_tiling(const Contour& p, const Contour& q, TileCost cost = TileCost::kArea);
// Every start tried in full, O(m n^2): only to prove optimal_tiling optimal in tests.
Band optimal_tiling_brute_force(const Contour& p, const Contour& q, TileCost cost = TileCost::kArea);

}  // namespace lw::tiling
