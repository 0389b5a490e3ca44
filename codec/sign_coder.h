// Context-coded signs of a plane's nonzero values, for tiles whose signs are
// not random (measured: photographs that went through JPEG, whose bands
// keep neighbouring coefficients of one sign: 1/6 of a sign bit saved there,
// about 4% of the tile; under 1% on other photographs and on 16-bit data,
// where the encoder keeps the signs raw, which decodes faster). Internal to
// coefficient_codec.cpp.
//
// Each nonzero value's sign, in raster order, is one binary rANS symbol with
// an adaptive probability chosen by the signs of its left and upper
// neighbours (-, 0, +: 9 contexts). One pass after the plane coder's, so the
// token chains stay as they are.
#pragma once
#include <cstddef>
#include <cstdint>

#include "codec/rans.h"

namespace lw::codec {

// An estimate of the bits (in 1/256 bit units) that coding the signs of v's
// nonzero values takes, to weigh against raw signs (one bit each), and how
// many values are nonzero.
uint64_t estimate_signs(const int32_t* v, int w, int h, std::ptrdiff_t stride, size_t* nonzero);

// Codes the signs of v's nonzero values into *rans. v must not hold -2^31
// (a magnitude no coded-sign plane has).
void encode_signs(const int32_t* v, int w, int h, std::ptrdiff_t stride, RansEncoder* rans);

// Negates the values of `out` (the magnitudes, 0 .. 2^31 - 1) whose signs
// *rans holds. The stream must have kRansReadAhead(w) readable bytes behind
// it. Returns false on data running out; the caller checks finished().
bool decode_signs(RansDecoder* rans, int w, int h, int32_t* out, std::ptrdiff_t stride);

}  // namespace lw::codec
