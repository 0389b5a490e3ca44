#include "viewer/scale_bar.h"

#include <cmath>
#include <cstdio>

namespace lw::viewer {

Units Units::of(const std::array<float, 3>& s, const std::string& unit_name) {
  Units u;
  if (s[0] == 1 && s[1] == 1 && s[2] == 1) return u;  // unknown spacing: samples
  u.x = s[0];
  u.y = s[1];
  u.name = unit_name.empty() ? "units" : unit_name;
  return u;
}

std::string format_length(float v, const Units& u) {
  char buf[64];
  // Six significant digits: positions of large images read "1234 px", not
  // "1.23e+03 px", and float noise (0.3 * 123 = 36.899998) still rounds away.
  std::snprintf(buf, sizeof buf, "%.6g %s", v, u.name.c_str());
  return buf;
}

ScaleBar scale_bar(const Units& u, int level, float scale, float max_pixels) {
  ScaleBar b;
  const double per_pixel = u.x * std::ldexp(1.0, level) / scale;  // units per screen pixel
  if (!(per_pixel > 0) || !(max_pixels > 0)) return b;
  const double most = per_pixel * max_pixels;
  double step = std::pow(10.0, std::floor(std::log10(most)));
  for (const double m : {5.0, 2.0, 1.0})
    if (step * m <= most) {
      step *= m;
      break;
    }
  b.length = static_cast<float>(step);
  b.pixels = static_cast<float>(step / per_pixel);
  b.label = format_length(b.length, u);
  return b;
}

}  // namespace lw::viewer
