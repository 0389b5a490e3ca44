// The argument checks every tile entry point makes first.
#pragma once
#include <cstddef>
#include <string>

#include "codec/coefficient_codec.h"

namespace lw::codec {

inline void check_tile_args(const char* what, const void* values, int w, int h, std::ptrdiff_t stride) {
  if (w < 1 || h < 1 || w > kMaxTileSide || h > kMaxTileSide)
    throw CodecError(std::string(what) + ": tile size " + std::to_string(w) + "x" + std::to_string(h) +
                     " outside 1.." + std::to_string(kMaxTileSide));
  if (stride < w) throw CodecError(std::string(what) + ": row stride smaller than the width");
  if (values == nullptr) throw CodecError(std::string(what) + ": no tile buffer");
}

}  // namespace lw::codec
