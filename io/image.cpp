#include "io/image.h"

#include <stdexcept>

namespace lw {

const char* pixel_type_name(PixelType t) {
  switch (t) {
    case PixelType::kUInt8: return "uint8";
    case PixelType::kUInt16: return "uint16";
    case PixelType::kHalf: return "half";
    case PixelType::kFloat: return "float";
  }
  return "?";
}

PixelType parse_pixel_type(const std::string& s) {
  for (PixelType t : {PixelType::kUInt8, PixelType::kUInt16, PixelType::kHalf, PixelType::kFloat})
    if (s == pixel_type_name(t)) return t;
  throw std::invalid_argument("unknown pixel type '" + s + "'");
}

bool is_integer(PixelType t) { return t == PixelType::kUInt8 || t == PixelType::kUInt16; }

double pixel_type_max(PixelType t) {
  return t == PixelType::kUInt8 ? 255.0 : t == PixelType::kUInt16 ? 65535.0 : 0.0;
}

}  // namespace lw
