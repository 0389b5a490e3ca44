// The plane coder's model, shared by its encoder and decoder (and the
// reference decoder the tests keep, tests/codec/reference_plane_decoder.cpp):
// the token tables, the context classes, the adaptive models of one plane
// and the rows of neighbour magnitudes. Internal to codec/; every table here
// is part of the format (see plane_coder.cpp for the model in words).
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "codec/adaptive_cdf.h"
#include "codec/fine_token_priors.h"
#include "codec/plane_coder.h"
#include "codec/token_priors.h"

namespace lw::codec::plane {

constexpr int kEscapeToken = AdaptiveCdf::kSymbols - 1;  // tokens >= 15 escape
constexpr int kPad = 2;                                   // zero columns each side of a row
constexpr uint32_t kMagnitudeCap = 0x3fff;                // neighbours count at most this

// Branch-free (2x + 1 is never 0).
inline int bit_length(uint32_t x) { return 63 - __builtin_clzll(uint64_t{x} << 1 | 1); }

inline uint32_t magnitude(int32_t v) { return v < 0 ? 0u - static_cast<uint32_t>(v) : static_cast<uint32_t>(v); }

// 0 for 0, 1 for 1, then 1 + bit_length(m - 1): 2, 3-4, 5-8, ... up to 32.
// Branch-free: for m = 0, m - 1 wraps and the mask clears the result.
inline int token_of(uint32_t m) { return (1 + bit_length(m - 1)) & -static_cast<int>(m != 0); }

// Activity to class, in half-octaves: 0, 1, 2, 3, 4-5, 6-7, 8-11, 12-15, ...
// up to kClasses - 1. A plain table lookup of every activity there can be
// (it is on the decoder's chain, which a range test would lengthen): 128 KiB,
// of which a photograph's bands touch the first few lines.
constexpr uint32_t kMaxActivity = 8 * kMagnitudeCap;
struct ClassTable {
  uint8_t of[kMaxActivity + 1];
  constexpr ClassTable() : of() {
    uint32_t h = 0;
    for (uint32_t a = 0; a <= kMaxActivity; ++a) {
      if (a >= 4) {  // 2 b + the bit below the top one, b the top bit's place
        const uint32_t b = 31 - static_cast<uint32_t>(__builtin_clz(a));
        h = 2 * b + ((a >> (b - 1)) & 1);
      } else {
        h = a;
      }
      of[a] = static_cast<uint8_t>(8 * (h < kClasses ? h : kClasses - 1));
    }
  }
};
// The class times 8: a model's byte offset in an array of 64-byte models is
// then one scaled address (x8) away, with no shift on the decoder's chain.
inline constexpr ClassTable kClassOf;
inline uint32_t activity_class(uint32_t a) { return kClassOf.of[a] / 8u; }

// The adaptation rate (a step of 2^-rate) for the row after values_before_row
// values: from the priors' first guess to steadier. (Tuned on photographs:
// per-row rates cost nothing per value and came within 0.05% of counting
// per context.)
inline int adaptation_rate(int values_before_row) {
  return values_before_row < 128 ? 5 : values_before_row < 512 ? 6 : values_before_row < 2048 ? 7 : 8;
}

// For tokens 0..14: raw bits after the token (the magnitude's low bits and
// the sign; none for zero), and the smallest magnitude of the token; for
// tokens 0..15 the magnitude that stands for the token as a left neighbour
// (octaves: 3 for 3-4, 6 for 5-8, ...; half-octaves: 6 for 5-6, 8 for 7-8,
// 11 for 9-12, ..., 192 for the escape).
struct TokenTables {
  uint8_t raw_bits[kEscapeToken];
  uint32_t base[kEscapeToken];
  uint32_t neighbour[kEscapeToken + 1];
  constexpr explicit TokenTables(TokenSet set) : raw_bits(), base(), neighbour() {
    if (set == TokenSet::kOctaves) {
      for (int t = 0; t < kEscapeToken; ++t) {
        raw_bits[t] = static_cast<uint8_t>(t == 0 ? 0 : t < 2 ? 1 : t - 1);
        base[t] = t < 2 ? t : 1 + (1u << (t - 2));
      }
      for (int t = 0; t <= kEscapeToken; ++t) neighbour[t] = t <= 2 ? t : 3u << (t - 3);
      return;
    }
    // 0..4 alone, then halves of octaves: tokens 5 + 2j and 6 + 2j cover
    // 2^(j+2) + 1 ... + 2^(j+1) and the 2^(j+1) above, with j + 1 low bits.
    for (int t = 0; t < kEscapeToken; ++t) {
      if (t <= 4) {
        base[t] = static_cast<uint32_t>(t);
        raw_bits[t] = static_cast<uint8_t>(t == 0 ? 0 : 1);
      } else {
        const int j = (t - 5) / 2;
        base[t] = (1u << (j + 2)) + 1 + ((t - 5) % 2 ? 1u << (j + 1) : 0);
        raw_bits[t] = static_cast<uint8_t>(j + 2);
      }
      neighbour[t] = t <= 4 ? base[t] : base[t] + (1u << (raw_bits[t] - 1)) / 2;
    }
    neighbour[kEscapeToken] = 192;
  }
};
inline constexpr TokenTables kToken(TokenSet::kOctaves);
inline constexpr TokenTables kFineToken(TokenSet::kHalfOctaves);
// The escape threshold of the half-octaves: magnitudes above code m - 128.
constexpr uint32_t kFineEscape = 128;

// The half-octave token of each magnitude up to 129 (the escape).
struct FineSymbols {
  uint8_t of[kFineEscape + 2];
  constexpr FineSymbols() : of() {
    for (uint32_t m = 0; m <= kFineEscape + 1; ++m) {
      int t = kEscapeToken;
      for (int s = 0; s < kEscapeToken; ++s)
        if (m >= kFineToken.base[s] && m < kFineToken.base[s] + (s == 0 ? 1u : 1u << (kFineToken.raw_bits[s] - 1)))
          t = s;
      of[m] = static_cast<uint8_t>(t);
    }
  }
};
inline constexpr FineSymbols kFineSymbol;

// The coder's state for one plane. It holds copies of the small tables as
// well: on the stack they are addressed without a register of their own.
// The token tables again, indexed by the decoder's form of a token symbol
// s, AdaptiveCdf::find_pc()'s 2 (15 - s) (0 for the escape), so that the
// decoder's chain needs no step from one to the other.
struct PcTokenTables {
  uint32_t neighbour[32];
  uint32_t base[32];
  uint8_t raw_bits[32];
  constexpr explicit PcTokenTables(const TokenTables& t) : neighbour(), base(), raw_bits() {
    for (int s = 0; s <= kEscapeToken; ++s) {
      const int pc = 2 * (kEscapeToken - s);
      neighbour[pc] = t.neighbour[s];
      if (s < kEscapeToken) {
        base[pc] = t.base[s];
        raw_bits[pc] = t.raw_bits[s];
      }
    }
  }
};
inline constexpr PcTokenTables kPcToken(kToken);
inline constexpr PcTokenTables kPcFineToken(kFineToken);

// kTargets by find_pc()'s form: of[pc / 2] is the target of symbol 15 - pc / 2.
struct alignas(32) PcCdfTargets {
  alignas(32) int16_t of[16][16];
  constexpr PcCdfTargets() : of() {
    for (int j = 0; j < 16; ++j)
      for (int i = 0; i < 16; ++i) of[j][i] = kTargets.of[15 - j][i];
  }
  // pc is even (0..30): row pc / 2, indexed as a row (not past of[0]).
  const int16_t* of_pc(uint32_t pc) const { return of[pc >> 1]; }
};
inline constexpr PcCdfTargets kPcTargets{};

struct Models {
  AdaptiveCdf tokens[kClasses];
  AdaptiveCdf escape;  // the rare huge magnitudes (see encode_value())
  TokenTables token;
  CdfTargets targets = kTargets;
  PcTokenTables pc_token;
  PcCdfTargets pc_targets = kPcTargets;
  bool fine;                 // TokenSet::kHalfOctaves
  bool row_escapes = false;  // decoding: the row's tokens include an escape

  static_assert(sizeof(AdaptiveCdf) == 64, "kClassOf holds byte offsets / 8 of 64-byte models");
  AdaptiveCdf& model(uint32_t activity) {
    return *reinterpret_cast<AdaptiveCdf*>(reinterpret_cast<char*>(tokens) + 8 * size_t{kClassOf.of[activity]});
  }

  explicit Models(TokenSet set)
      : token(set == TokenSet::kOctaves ? kToken : kFineToken),
        pc_token(set == TokenSet::kOctaves ? kPcToken : kPcFineToken),
        fine(set == TokenSet::kHalfOctaves) {
    for (int k = 0; k < kClasses; ++k) tokens[k].set(fine ? kFineTokenPriors[k] : kTokenPriors[k]);
    int16_t uniform[AdaptiveCdf::kSymbols];
    for (int i = 0; i < AdaptiveCdf::kSymbols; ++i) uniform[i] = static_cast<int16_t>(i * (kProbScale / 16));
    escape.set(uniform);
  }
};

// Three rows of neighbour magnitudes (capped), padded with zeros so that
// the neighbourhood needs no edge tests, and the part of each activity that
// comes from the rows above, made once per row for both halves.
class MagnitudeRows {
 public:
  // The buffers are per thread, so that a warm thread allocates nothing;
  // `slot` (0 or 1) picks one of two sets, for two planes coded at once.
  explicit MagnitudeRows(int w, int slot = 0) : w_(w), store_(store_buffer(slot)), above_(above_buffer(slot)) {
    const size_t row = static_cast<size_t>(w) + 2 * kPad;
    store_.assign(3 * row, 0);
    above_.resize(static_cast<size_t>(w));  // start_row() writes it before it is read
    up2_ = store_.data() + kPad;
    up_ = up2_ + row;
    cur_ = up_ + row;
  }
  // Call before coding a row: fills above() from the rows before it.
  void start_row() {
    for (int x = 0; x < w_; ++x) above_[x] = 2u * up_[x] + up_[x - 1] + up_[x + 1] + up2_[x];
  }
  const uint32_t* above() const { return above_.data(); }
  uint16_t* cur() { return cur_; }
  void next_row() {
    uint16_t* t = up2_;
    up2_ = up_;
    up_ = cur_;
    cur_ = t;  // its padding is still zero; its body is written before it is read
  }

 private:
  static std::vector<uint16_t>& store_buffer(int slot) {
    thread_local std::vector<uint16_t> b[2];
    return b[slot];
  }
  static std::vector<uint32_t>& above_buffer(int slot) {
    thread_local std::vector<uint32_t> b[2];
    return b[slot];
  }
  int w_;
  std::vector<uint16_t>& store_;
  std::vector<uint32_t>& above_;
  uint16_t* up2_;
  uint16_t* up_;
  uint16_t* cur_;
};

inline uint16_t capped(uint32_t m) { return static_cast<uint16_t>(std::min(m, kMagnitudeCap)); }

// The magnitude that stands for token t (0..15) as a left neighbour.
inline uint32_t token_magnitude(uint32_t t) { return kToken.neighbour[t]; }

}  // namespace lw::codec::plane
