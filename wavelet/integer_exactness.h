// Whether float32 keeps integer images exact through a transform: rounding
// the reconstruction must give back every original 8- or 16-bit pixel.
#pragma once
#include "wavelet/filter_set.h"

namespace lw {

// The measured limit of filter_set.h for `bits` (8 or 16): the deepest
// level count that is exact, or -1 for no limit.
int exact_levels_limit(const FilterSet& filters, int bits);

// Throws WaveletError with advice when `levels` exceeds that limit.
void check_integer_exactness(const FilterSet& filters, int bits, int levels);

}  // namespace lw
