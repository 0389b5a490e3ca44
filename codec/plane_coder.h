// The context-modelled coder of one plane of int32 values (wavelet
// coefficients, or prediction residuals of a smooth band). Internal to
// coefficient_codec.cpp; the blob framing lives there.
#pragma once
#include <cstddef>
#include <cstdint>

#include "codec/bit_io.h"
#include "codec/rans.h"

namespace lw::codec {

// Context classes of the token model and the largest neighbourhood activity
// (weights 2+2+1+1+1+1 times the largest token context, 15).
constexpr int kClasses = 32;
constexpr int kMaxActivity = 8 * 15;

// Codes the w x h values (row stride `stride`): one adaptive token per value,
// into `top_rans` for rows [0, ceil(h/2)) and into `bottom_rans` for the rest
// (unused when h == 1); the sign and the low bits of each magnitude into `bits`.
void encode_plane(const int32_t* v, int w, int h, std::ptrdiff_t stride, RansEncoder* top_rans,
                  RansEncoder* bottom_rans, BitWriter* bits);

// Decodes what encode_plane coded (bottom_rans is not used when h == 1).
// The streams must have kRansReadAhead(w) and kBitReadAhead(2 * 33 * w)
// readable bytes behind them. Returns false on a token sequence no encoder
// makes or data running out; the caller must also check the decoders finished().
bool decode_plane(RansDecoder* top_rans, RansDecoder* bottom_rans, BitReader* bits, int w, int h, int32_t* out,
                  std::ptrdiff_t stride);

// For training the priors (codec/tools/train_priors.cpp): adds how often
// each token (escape = 15) followed each context class in this plane.
void count_contexts(const int32_t* v, int w, int h, std::ptrdiff_t stride, uint64_t (*counts)[16]);

}  // namespace lw::codec
