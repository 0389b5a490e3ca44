// main's one-pass plane decoder (see reference_plane_decoder.cpp), for tests.
#pragma once
#include <cstddef>
#include <cstdint>

#include "codec/plane_coder.h"

namespace lw::codec {

// What decode_plane() was at commit 41f7e88: same arguments, same result.
bool decode_plane_reference(TokenSet set, RansDecoder* left_rans, RansDecoder* right_rans, BitReader* bits, int w,
                            int h, int rows, int32_t* out, std::ptrdiff_t stride);

}  // namespace lw::codec
