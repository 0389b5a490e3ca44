#include "common/image.h"

#include <stdexcept>

namespace lw {

const char* pixel_type_name(PixelType t) {
  switch (t) {
    case PixelType::kUInt8: return "uint8";
    case PixelType::kUInt16: return "uint16";
    case PixelType::kInt16: return "int16";
    case PixelType::kHalf: return "half";
    case PixelType::kFloat: return "float";
  }
  return "?";
}

PixelType parse_pixel_type(const std::string& s) {
  for (PixelType t : {PixelType::kUInt8, PixelType::kUInt16, PixelType::kInt16, PixelType::kHalf, PixelType::kFloat})
    if (s == pixel_type_name(t)) return t;
  throw std::invalid_argument("unknown pixel type '" + s + "'");
}

bool is_integer(PixelType t) { return t == PixelType::kUInt8 || t == PixelType::kUInt16 || t == PixelType::kInt16; }

double pixel_type_min(PixelType t) { return t == PixelType::kInt16 ? -32768.0 : 0.0; }

double pixel_type_max(PixelType t) {
  return t == PixelType::kUInt8 ? 255.0 : t == PixelType::kUInt16 ? 65535.0 : t == PixelType::kInt16 ? 32767.0 : 0.0;
}

int pixel_type_bits(PixelType t) { return t == PixelType::kUInt8 ? 8 : is_integer(t) ? 16 : 0; }

}  // namespace lw
