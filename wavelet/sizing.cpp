#include "wavelet/sizing.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <string>

#include "wavelet/error.h"

namespace lw {

int padded_length(int n, int levels) {
  const long long step = 1LL << levels;
  return static_cast<int>((n + step - 1) / step * step);
}

int max_levels(int n, const BalancedScheme& scheme) {
  int best = 0;
  for (int L = 1; L < 31 && (1LL << L) <= n; ++L) {
    const int coarse = padded_length(n, L) >> L;
    if (coarse < scheme.level(L).min_coarse) break;
    best = L;
  }
  return best;
}

int max_levels(int width, int height, const BalancedScheme& scheme) {
  return std::min(max_levels(width, scheme), max_levels(height, scheme));
}

void check_levels_1d(int n, int levels, const BalancedScheme& scheme, const char* operation) {
  if (levels < 0) throw WaveletError(operation, "levels must be >= 0");
  for (int k = 1; k <= levels; ++k) {
    const int fine = n >> (k - 1);
    if (fine % 2 != 0 || (fine / 2) < scheme.level(k).min_coarse)
      throw WaveletError(operation, std::to_string(levels) + " levels do not fit a length of " +
                                        std::to_string(n) + " with filter " + scheme.filters().name +
                                        " (at most " + std::to_string(max_levels(n, scheme)) +
                                        " after padding)");
  }
}

void check_levels(int width, int height, int levels, const BalancedScheme& scheme,
                  const char* operation) {
  if (width <= 0 || height <= 0) throw WaveletError(operation, "empty image");
  check_levels_1d(width, levels, scheme, operation);
  check_levels_1d(height, levels, scheme, operation);
}

double largest_float_input(const FilterSet& f, int levels) {
  double norm = 1;
  for (const std::vector<double>* taps : {&f.a, &f.b, &f.p, &f.q}) {
    double l1 = 0;
    for (double t : *taps) l1 += std::fabs(t);
    norm = std::max(norm, l1);
  }
  return FLT_MAX / 16 / std::pow(norm, 2.0 * levels + 2);
}

}  // namespace lw
