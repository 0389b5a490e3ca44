// The order in which the one-machine streaming float build (build_store:
// balanced padded build_float_layout_slice into an OpenEXR store's writer) finishes a
// slice's tiles. An OpenEXR file keeps its tiles in the order they were
// written, so a merge of band tasks (store_merge.h) writes them in this
// order to give the one-machine build's bytes.
#pragma once
#include <utility>
#include <vector>

#include "wavelet/balanced_scheme.h"

namespace lw {

// Tiles (tx, ty) of a PW x PH (padded) transform in tiles of T at `levels`
// levels: a tile is finished by the decomposer output that brings its last
// samples; tiles finished by one output go left to right (the writer's
// runs). Found by running the decomposer dry on a narrow image (which
// outputs come out when depends on the rows, not the width), so it costs
// next to nothing. Throws WaveletError for sizes the levels do not fit.
std::vector<std::pair<int, int>> streaming_tile_order(const BalancedScheme& scheme, int PW, int PH, int T, int levels);

}  // namespace lw
