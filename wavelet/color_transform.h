// Reversible colour transforms for integer RGB(A) (alpha and any further
// channels pass through): the three colour channels become a luma-like
// channel and two colour differences, which a coefficient coder packs far
// tighter than three strongly correlated channels. Integer in, integer out,
// exactly invertible; applied per row before the wavelet transform and
// undone after reconstruction, at any level.
//   kRct:    JPEG 2000's RCT: Y = floor((R + 2G + B) / 4), U = B - G, V = R - G
//   kYCoCgR: Malvar and Sullivan's YCoCg-R: Co = R - B, t = B + floor(Co/2),
//            Cg = G - t, Y = t + floor(Cg/2)
#pragma once
#include <cstdint>
#include <string>

namespace lw {

enum class ColorTransform { kNone, kRct, kYCoCgR };

const char* color_transform_name(ColorTransform c);  // "none", "rct", "ycocg-r"
// Throws std::invalid_argument naming the known ones.
ColorTransform parse_color_transform(const std::string& s);

// In place on `count` samples of three planes (r, g, b in the input's order).
void forward_color(ColorTransform c, int32_t* r, int32_t* g, int32_t* b, size_t count);
void inverse_color(ColorTransform c, int32_t* r, int32_t* g, int32_t* b, size_t count);

}  // namespace lw
