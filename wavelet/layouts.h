// The 2D layouts a transform can use. Balanced is the seed's (Figure 1);
// standard and nonstandard are the primer's two 2D decompositions
// (Stollnitz et al. part 1, section 3.1), here with any filter set:
//   standard:    the full L-level 1D transform of every row, then of every
//                column;
//   nonstandard: per level, one step on every row of the current coarse
//                square, then one on every column of it (three detail
//                quadrants per level).
#pragma once
#include <string>

#include "wavelet/balanced_transform.h"

namespace lw {

enum class Layout { kBalanced, kStandard, kNonstandard };
const char* layout_name(Layout l);           // "balanced", "standard", "nonstandard"
Layout parse_layout(const std::string& s);   // throws WaveletError

// In place, like BalancedTransform2D; reconstruct stops at level `to_level`
// with that approximation in the top-left (W >> to_level) x (H >> to_level).
template <class T>
void decompose(PlaneView<T> plane, const BalancedScheme& scheme, int levels, Layout layout,
               TransformOptions options = {});
template <class T>
void reconstruct(PlaneView<T> plane, const BalancedScheme& scheme, int levels, int to_level, Layout layout,
                 TransformOptions options = {});

}  // namespace lw
