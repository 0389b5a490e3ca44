#include "viewer/context_levels.h"

#include <algorithm>
#include <cmath>

namespace lw::viewer {
namespace {

long long samples_of(const PartHeader& h, int level) {
  const LevelExtent e = original_extent(h, level);
  return static_cast<long long>(e.width) * e.height;
}

}  // namespace

int default_context_level(const PartHeader& h, float panel_width, float panel_height) {
  const double budget = 2.0 * std::max(1.f, panel_width) * std::max(1.f, panel_height);
  int d = 0;
  while (d < h.levels && static_cast<double>(samples_of(h, d)) > budget) ++d;
  return std::max(d, std::min(2, h.levels));
}

int overview_level(const PartHeader& h, int d) {
  int o = std::clamp(d, 0, h.levels);
  while (o < h.levels && samples_of(h, o) > kOverviewSamples) ++o;
  return o;
}

int draw_level(int d, float scale, int levels) {
  if (!(scale > 0) || scale >= 1) return std::min(d, levels);
  // Level d + k has 2^k level-d samples per side: scale * 2^k <= 1.
  const int k = static_cast<int>(std::floor(std::log2(1.0 / scale) + 1e-6));
  return std::clamp(d + k, d, std::max(d, levels));
}

}  // namespace lw::viewer
