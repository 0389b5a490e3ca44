// An image as the core sees it: float planes in the input's own units
// (an 8-bit pixel of 200 is 200.0f, not 0.78), plus what is needed to write
// it back in its original type.
#pragma once
#include <string>
#include <vector>

namespace lw {

// The pixel types Lenswave reads and writes, by OIIO's names.
enum class PixelType { kUInt8, kUInt16, kInt16, kHalf, kFloat };
const char* pixel_type_name(PixelType t);          // "uint8", "uint16", "int16", "half", "float"
PixelType parse_pixel_type(const std::string& s);  // throws std::invalid_argument
bool is_integer(PixelType t);
// Range of an integer type (0..255, 0..65535, -32768..32767); unused for float types.
double pixel_type_min(PixelType t);
double pixel_type_max(PixelType t);
// Bits of an integer type (8 or 16), 0 for float types.
int pixel_type_bits(PixelType t);

struct Image {
  int width = 0, height = 0;
  std::vector<std::string> channel_names;  // e.g. {"R","G","B"} or {"Y"}
  PixelType pixel_type = PixelType::kFloat;
  std::vector<float> planes;  // channel after channel, each width x height, row-major

  int channels() const { return static_cast<int>(channel_names.size()); }
  float* plane(int c) { return planes.data() + static_cast<size_t>(c) * width * height; }
  const float* plane(int c) const { return planes.data() + static_cast<size_t>(c) * width * height; }
};

}  // namespace lw
