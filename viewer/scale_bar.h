// Scale bars and readouts in the store's physical units: a sample of level
// k spans 2^k times the level-0 spacing. A store without spacing (1,1,1,
// the default when unknown) is unitless and measured in level-0 samples.
#pragma once
#include <array>
#include <string>

namespace lw::viewer {

struct Units {
  float x = 1, y = 1;     // level-0 sample size
  std::string name = "px";  // "px": unitless, level-0 samples
  static Units of(const std::array<float, 3>& spacing, const std::string& unit_name);
};

struct ScaleBar {
  float length = 0;   // in units
  float pixels = 0;   // on screen
  std::string label;  // "50 mm"
};

// The bar of a 1-2-5 length closest below `max_pixels` screen pixels, for
// an image whose samples are at level `level` and drawn `scale` screen
// pixels per sample.
ScaleBar scale_bar(const Units& u, int level, float scale, float max_pixels);

// "12.5 mm" / "301 px": a length with its unit, 3 significant digits.
std::string format_length(float v, const Units& u);

}  // namespace lw::viewer
