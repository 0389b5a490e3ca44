// Measures, per filter set, how deep a float32 balanced transform keeps 8-
// and 16-bit images exact (every pixel back after rounding). Prints the
// worst round-trip error per level count and the limit that filter_tables.cpp
// records (deepest L whose worst error stays <= 0.25, half the rounding
// margin, for every depth up to L).
//   usage: measure_integer_exactness [max_levels (default 11)]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "wavelet/balanced_transform.h"
#include "wavelet/sizing.h"

int main(int argc, char** argv) {
  const int max_l = argc > 1 ? std::atoi(argv[1]) : 11;
  for (const lw::FilterSet& f : lw::filter_sets()) {
    const lw::BalancedScheme& s = lw::BalancedScheme::of(f);
    for (int bits : {8, 16}) {
      const float top = static_cast<float>((1 << bits) - 1);
      int limit = -1;
      bool broken = false;
      std::printf("%-21s %2d-bit:", f.name.c_str(), bits);
      for (int L = 1; L <= max_l; ++L) {
        const int side = (s.level(L).min_coarse + 1) << L;
        const size_t n = static_cast<size_t>(side) * side;
        std::vector<float> img(n), orig(n);
        double worst = 0;
        std::mt19937 rng(L * 31 + bits);
        for (int pattern = 0; pattern < 3; ++pattern) {
          for (size_t i = 0; i < n; ++i) {
            const int x = static_cast<int>(i % side), y = static_cast<int>(i / side);
            orig[i] = pattern == 0   ? static_cast<float>(rng() % (1u << bits))          // uniform noise
                      : pattern == 1 ? (((x + y) & 1) ? top : 0.f)                       // checkerboard
                                     : ((rng() & 1) ? top : 0.f);                        // binary noise
          }
          img = orig;
          lw::PlaneView<float> p{img.data(), side, side, side};
          lw::balanced_decompose(p, s, L);
          lw::balanced_reconstruct(p, s, L);
          for (size_t i = 0; i < n; ++i) worst = std::max(worst, std::fabs(static_cast<double>(img[i]) - orig[i]));
        }
        std::printf(" %d:%.3g", L, worst);
        std::fflush(stdout);
        if (worst > 0.25) broken = true;
        if (!broken) limit = L;
      }
      std::printf("  -> limit %s\n", limit == max_l ? "any (within measured depth)" : std::to_string(limit).c_str());
    }
  }
}
