// The context-modelled coder of one plane of int32 values (wavelet
// coefficients, or prediction residuals of a smooth band). Internal to
// coefficient_codec.cpp; the blob framing lives there.
#pragma once
#include <cstddef>
#include <cstdint>

#include "codec/bit_io.h"
#include "codec/rans.h"

namespace lw::codec {

// Context classes of the token model (half-octaves of neighbourhood activity).
constexpr int kClasses = 32;
// The escape model's adaptation rate.
constexpr int kEscapeRate = 5;
// Raw bits after a token below the escape (token 14: 12 low bits and the sign).
constexpr int kMaxTokenRawBits = 13;
// The most raw bits a row of w values reads (an escaped value: at most 5 + 31).
constexpr size_t kMaxRowRawBits(size_t w) { return 36 * w; }

// The magnitude buckets the tokens stand for.
//   kOctaves      0, 1, 2, 3-4, 5-8, ... 4097-8192, escape (above): any tile
//   kHalfOctaves  0, 1, 2, 3, 4, 5-6, 7-8, 9-12, 13-16, ... 97-128, escape
//                 (above): the bit below the top one is in the token, so it
//                 is modelled in context rather than sent raw; for tiles
//                 whose magnitudes are mostly below 129 (detail bands)
enum class TokenSet { kOctaves, kHalfOctaves };

// Codes the w x h values (row stride `stride`): one adaptive token per value,
// into `left_rans` for the columns [0, ceil(w/2)) and into `right_rans` for
// the others (unused when w == 1); the sign and the low bits of each
// magnitude into `bits`.
void encode_plane(const int32_t* v, int w, int h, std::ptrdiff_t stride, TokenSet set, RansEncoder* left_rans,
                  RansEncoder* right_rans, BitWriter* bits);

// Decodes what encode_plane coded (right_rans is not used when w == 1). The
// streams must have kRansReadAhead(w) and kBitReadAhead(kMaxRowRawBits(w))
// readable bytes behind them. Returns false on a token sequence no encoder
// makes or data running out; the caller must also check the decoders finished().
// Only the first `rows` rows (1..h) are decoded; the decoders are then
// where that row leaves them.
bool decode_plane(TokenSet set, RansDecoder* left_rans, RansDecoder* right_rans, BitReader* bits, int w, int h,
                  int rows, int32_t* out, std::ptrdiff_t stride);

// One plane for decode_plane_pair(): decode_plane()'s arguments.
struct PlaneToDecode {
  TokenSet set;
  RansDecoder* left;
  RansDecoder* right;  // unused when w == 1
  BitReader* bits;
  int w, h, rows;
  int32_t* out;
  std::ptrdiff_t stride;
};

// Decodes two planes of the same width at once, the same as decode_plane()
// on each (valid[0] for a, valid[1] for b), with the chains of both
// interleaved: one plane's chains leave the core idle most of the time
// (see plane_coder.cpp). `a` and `b` must not share a stream or output.
void decode_plane_pair(const PlaneToDecode& a, const PlaneToDecode& b, bool valid[2]);

// The token set that codes the plane smaller, judged cheaply (half-octaves
// unless more than 1/kFineEscapeShare of the values would escape).
constexpr int kFineEscapeShare = 64;
TokenSet choose_token_set(const int32_t* v, int w, int h, std::ptrdiff_t stride);

// For training the priors (codec/tools/train_priors.cpp): adds how often
// each octave token (escape = 15) followed each context class in this plane.
void count_contexts(const int32_t* v, int w, int h, std::ptrdiff_t stride, uint64_t (*counts)[16]);

}  // namespace lw::codec
