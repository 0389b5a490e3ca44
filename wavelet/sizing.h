// Sizes and depths, apart from the loops that fill them.
#pragma once
#include "wavelet/balanced_scheme.h"

namespace lw {

// Samples per line at level k of a line of n (exact) samples.
inline int level_length(int n, int k) { return n >> k; }

// ceil(n / 2^levels) * 2^levels: the length lossless padding brings n to.
int padded_length(int n, int levels);

// Deepest number of levels for a line of n samples with lossless padding:
// the coarse line keeps at least the scheme's minimum length and 2^L <= n.
int max_levels(int n, const BalancedScheme& scheme);
int max_levels(int width, int height, const BalancedScheme& scheme);

// Throws WaveletError("<operation>", ...) unless `levels` levels fit an exact
// (already padded) size: every level's length even and at least the minimum.
void check_levels(int width, int height, int levels, const BalancedScheme& scheme,
                  const char* operation);
void check_levels_1d(int n, int levels, const BalancedScheme& scheme, const char* operation);

// The largest input magnitude the float32 transform takes at this depth
// without overflowing: every 2D level filters each sample twice, and no
// filter multiplies a magnitude by more than its l1 norm, so FLT_MAX over the
// largest norm to the power 2 * levels + 2 (the reconstruction's synthesis
// on top), with a factor 16 for boundary filters and error sums.
double largest_float_input(const FilterSet& filters, int levels);

}  // namespace lw
