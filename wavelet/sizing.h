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

}  // namespace lw
