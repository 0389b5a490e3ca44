// Samples of an 8- or 16-bit file (as its reader decoded them, in the
// machine's byte order) converted to the pixel type a caller asked for.
// Header-only: the PNG module (io/png_module.cpp) links none of io/.
#pragma once
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "common/image.h"

namespace lw {

// n samples from `src` (uint16 if `wide`, else uint8) into `out` as `type`.
inline void convert_native_samples(const uint8_t* src, bool wide, size_t n, PixelType type, void* out) {
  const auto convert = [&](auto* dst) {
    using S = std::remove_pointer_t<decltype(dst)>;
    if (wide) {
      const auto* s = reinterpret_cast<const uint16_t*>(src);
      for (size_t i = 0; i < n; ++i) dst[i] = static_cast<S>(s[i]);
    } else {
      for (size_t i = 0; i < n; ++i) dst[i] = static_cast<S>(src[i]);
    }
  };
  switch (type) {
    case PixelType::kUInt8: convert(static_cast<uint8_t*>(out)); break;
    case PixelType::kUInt16: convert(static_cast<uint16_t*>(out)); break;
    case PixelType::kInt16: convert(static_cast<int16_t*>(out)); break;
    default: convert(static_cast<float*>(out)); break;
  }
}

}  // namespace lw
