// BandNormRows against BandNorms::weight at every sample: random sizes,
// depths and filter sets, as float and double.
#include "wavelet/band_norm_rows.h"

#include <gtest/gtest.h>

#include <random>

#include "wavelet/filter_set.h"

namespace lw {
namespace {

TEST(BandNormRows, EveryRowIsTheWeightsOfItsSamples) {
  std::mt19937 rng(4);
  const std::vector<FilterSet>& sets = filter_sets();
  for (int trial = 0; trial < 40; ++trial) {
    const int levels = 1 + static_cast<int>(rng() % 4);
    const int w = (8 + static_cast<int>(rng() % 60)) << levels, h = (8 + static_cast<int>(rng() % 60)) << levels;
    const BalancedScheme& scheme = BalancedScheme::of(sets[rng() % sets.size()].name);
    const BandNorms norms(scheme, w, h, levels);
    const BandNormRows<double> rows(norms, w, h, levels);
    const BandNormRows<float> frows(norms, w, h, levels);
    for (int y = 0; y < h; ++y) {
      const double* r = rows.row(y);
      const float* f = frows.row(y);
      for (int x = 0; x < w; ++x) {
        ASSERT_EQ(r[x], norms.weight(x, y)) << "trial " << trial << " at " << x << "," << y;
        ASSERT_EQ(f[x], static_cast<float>(norms.weight(x, y))) << "trial " << trial << " at " << x << "," << y;
      }
    }
  }
}

}  // namespace
}  // namespace lw
