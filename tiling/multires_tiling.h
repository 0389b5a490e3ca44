// Multiresolution tiling by the filter-bank method (Meyers sections 3.1,
// 3.2.1, 3.3): resample both contours to 2^k vertices, decompose them with
// the contour filter bank down to the base-case size, tile the base case
// optimally (Fuchs-Kedem-Uselton), then rebuild level by level: every edge
// of a refined contour splits, each new vertex is joined to the opposite
// vertex of its triangle, and spans are swapped locally while that lowers
// the cost, starting from every span of the previous level (the suspects).
#pragma once
#include "tiling/contour.h"

namespace lw::tiling {

struct MultiresOptions {
  int base = 64;          // base-case size: contours are decomposed to at most this many vertices
  int alpha_terms = 4;    // non-zero terms of the single-knot wavelet's alpha (Table 1: 4)
  TileCost cost = TileCost::kArea;
  double threshold = 0;   // single-wavelet only: a contour's wavelets under threshold x its largest are left out
};

struct MultiresResult {
  Band band;                    // between the contours below
  Contour p, q;                 // the contours the band refers to (resampled to 2^k vertices; with a
                                // single-wavelet threshold, the vertices kept)
  long long edges_examined = 0; // spans examined during local optimization
  int base_p = 0, base_q = 0;   // base-case sizes
  long long wavelets_added = 0; // single-wavelet only: wavelets used (both contours)
};

// Throws std::invalid_argument for contours under 3 points or a base under 4.
MultiresResult filter_bank_tiling(const Contour& p, const Contour& q, const MultiresOptions& options = {});

// The single-wavelet method (section 3.2.2): from the same optimal base
// case, wavelets are added one at a time, alternating contours, each contour
// in decreasing magnitude of (dx, dy); the knots a wavelet brings are merged
// into the contour (new vertices joined to the opposite vertex of the
// triangle they split) and every span incident on a vertex in the wavelet's
// range is a suspect. With a threshold the contours keep only the vertices
// the larger wavelets need. Same errors as filter_bank_tiling.
MultiresResult single_wavelet_tiling(const Contour& p, const Contour& q, const MultiresOptions& options = {});

}  // namespace lw::tiling
