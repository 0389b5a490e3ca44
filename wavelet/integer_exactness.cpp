#include "wavelet/integer_exactness.h"

#include <string>

#include "wavelet/error.h"

namespace lw {

int exact_levels_limit(const FilterSet& f, int bits) {
  return bits <= 8 ? f.exact_levels_8bit : f.exact_levels_16bit;
}

void check_integer_exactness(const FilterSet& f, int bits, int levels) {
  const int limit = exact_levels_limit(f, bits);
  if (limit >= 0 && levels > limit)
    throw WaveletError("build", "filter " + f.name + " keeps " + std::to_string(bits) +
                                    "-bit pixels exact in float32 only up to " + std::to_string(limit) +
                                    " levels (asked for " + std::to_string(levels) +
                                    "); use --levels " + std::to_string(limit) + " or another filter");
}

}  // namespace lw
