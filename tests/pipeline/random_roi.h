// A random query window inside a store's part, for the band tests: a level
// in [0, level_choices), levels up to it, a size and place that fit.
#pragma once
#include <random>

#include "store/part_header.h"
#include "wavelet/roi.h"

namespace lw::test {

inline RoiRequest random_roi(const PartHeader& h, int level_choices, std::mt19937& rng) {
  RoiRequest req;
  req.level = static_cast<int>(rng() % level_choices);
  req.levels_up = static_cast<int>(rng() % (req.level + 1));
  const int w = h.padded_width >> req.level, ht = h.padded_height >> req.level;
  req.width = 1 + static_cast<int>(rng() % w);
  req.height = 1 + static_cast<int>(rng() % ht);
  req.x = static_cast<int>(rng() % (w - req.width + 1));
  req.y = static_cast<int>(rng() % (ht - req.height + 1));
  return req;
}

}  // namespace lw::test
