// Greedy tilings for comparison (Meyers section 4, Figure 11): one step at
// a time from a start span, advancing the contour whose choice looks best
// locally. Christiansen-Sederberg: the shorter new span (diagonal).
// Ganapathy-Dennehy: the smaller normalized arc length reached.
#pragma once
#include "tiling/contour.h"

namespace lw::tiling {

enum class GreedyRule { kShorterDiagonal, kNormalizedArcLength };

// Starts at P_0 and its nearest vertex of Q; the band's cost is measured
// with `cost` (the greedy rule itself does not look at it).
Band greedy_tiling(const Contour& p, const Contour& q, GreedyRule rule, TileCost cost = TileCost::kArea);

}  // namespace lw::tiling
