#include "wavelet/color_transform.h"

#include <stdexcept>

namespace lw {
const char* color_transform_name(ColorTransform c) {
  switch (c) {
    case ColorTransform::kRct: return "rct";
    case ColorTransform::kYCoCgR: return "ycocg-r";
    default: return "none";
  }
}

ColorTransform parse_color_transform(const std::string& s) {
  if (s == "none") return ColorTransform::kNone;
  if (s == "rct") return ColorTransform::kRct;
  if (s == "ycocg-r" || s == "ycocg") return ColorTransform::kYCoCgR;
  throw std::invalid_argument("unknown colour transform '" + s + "' (known: rct, ycocg-r, none)");
}

// Sums are taken in int64 (>> is then floor division by a power of two)
// and wrapped back: damaged coefficients may hold
// anything, and the inverse must not overflow on them.
void forward_color(ColorTransform c, int32_t* r, int32_t* g, int32_t* b, size_t n) {
  if (c == ColorTransform::kRct) {
    for (size_t i = 0; i < n; ++i) {
      const int64_t R = r[i], G = g[i], B = b[i];
      r[i] = static_cast<int32_t>((R + 2 * G + B) >> 2);  // Y
      g[i] = static_cast<int32_t>(B - G);                 // U
      b[i] = static_cast<int32_t>(R - G);                 // V
    }
  } else if (c == ColorTransform::kYCoCgR) {
    for (size_t i = 0; i < n; ++i) {
      const int64_t R = r[i], G = g[i], B = b[i];
      const int64_t co = R - B, t = B + (co >> 1), cg = G - t;
      r[i] = static_cast<int32_t>(t + (cg >> 1));  // Y
      g[i] = static_cast<int32_t>(co);
      b[i] = static_cast<int32_t>(cg);
    }
  }
}

void inverse_color(ColorTransform c, int32_t* r, int32_t* g, int32_t* b, size_t n) {
  if (c == ColorTransform::kRct) {
    for (size_t i = 0; i < n; ++i) {
      const int64_t Y = r[i], U = g[i], V = b[i];
      const int64_t G = Y - ((U + V) >> 2);
      r[i] = static_cast<int32_t>(V + G);
      g[i] = static_cast<int32_t>(G);
      b[i] = static_cast<int32_t>(U + G);
    }
  } else if (c == ColorTransform::kYCoCgR) {
    for (size_t i = 0; i < n; ++i) {
      const int64_t Y = r[i], co = g[i], cg = b[i];
      const int64_t t = Y - (cg >> 1), G = cg + t, B = t - (co >> 1);
      r[i] = static_cast<int32_t>(B + co);
      g[i] = static_cast<int32_t>(G);
      b[i] = static_cast<int32_t>(B);
    }
  }
}

}  // namespace lw
