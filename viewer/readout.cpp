// The value readout under the cursor, the same for context and close-ups:
// every channel, and map coordinates at the image's own level.
#include "viewer/viewer_app.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "common/georef.h"
#include "viewer/panel_drawing.h"

namespace lw::viewer {

std::string ViewerApp::readout_of(const ViewImage& src, int sx, int sy, int level, int lx, int ly) const {
  // Where (level-0 coordinates, in the store's units), every channel's
  // value, and the map coordinates of the sample's centre when the store is
  // georeferenced.
  const int k = 1 << level;
  const Units& u = store_->units;
  std::string text = format_length(static_cast<float>(lx) * k * u.x, u) + ", " + format_length(static_cast<float>(ly) * k * u.y, u) + ":";
  char num[96];
  const float* v = src.at(sx, sy);
  for (int ch = 0; ch < src.channels; ++ch) {
    std::snprintf(num, sizeof num, " %g", v[ch]);
    text += num;
  }
  const PartHeader& h = store_->reader->header(state_.part);
  if (h.geo.valid) {
    const auto m = map_coordinates(h.geo, level_sampling(h, level), lx + 0.5, ly + 0.5);
    std::snprintf(num, sizeof num, "\nmap %.3f, %.3f", m[0], m[1]);
    text += num;
    const std::string crs = crs_name(h.geo);
    if (!crs.empty()) text += "  " + crs;
  }
  return text;
}

}  // namespace lw::viewer
