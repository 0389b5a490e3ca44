// An adaptive distribution over 16 symbols, for rans.h.
//
// Cumulative frequencies c[0..16] (c[0] = 0, c[16] = kProbScale),
// every symbol keeping at least kMinFreq. After each symbol the CDF moves a
// fraction 2^-rate of the way to the CDF of "that symbol, almost surely";
// the rate starts fast and slows as the context sees more symbols, so that a
// 64x64 tile learns quickly. Why no frequency ever reaches zero: the target
// gives each symbol >= kMinFreq, so does the current CDF, so does any convex
// mix of the two; the floored step errs by less than 1 and results are
// integers, so the gaps stay >= kMinFreq.
//
// Searching and updating are the decoder's inner loop: 16 x int16 fit one
// AVX2 register (two SSE2 ones), with a plain loop elsewhere.
#pragma once
#include <cstdint>
#include <cstring>

#include "codec/rans.h"

#if defined(__AVX2__)
#include <immintrin.h>
#elif defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace lw::codec {

// For update(): the CDF of "symbol s, almost surely", for each s: i kMinFreq
// up to s, kProbScale - (16 - i) kMinFreq above.
struct alignas(32) CdfTargets {
  alignas(32) int16_t of[16][16];
  constexpr CdfTargets() : of() {
    for (int s = 0; s < 16; ++s)
      for (int i = 0; i < 16; ++i)
        of[s][i] = static_cast<int16_t>(i > s ? static_cast<int>(kProbScale) - (16 - i) : i);
  }
};
inline constexpr CdfTargets kTargets{};

struct alignas(32) AdaptiveCdf {
  static constexpr int kSymbols = 16;
  static constexpr int kMinFreq = 1;  // kTargets assumes 1 and 16 symbols
  // c[0..15] < 2^15 compare as int16 lanes; c[16] is the constant kProbScale.
  uint16_t c[kSymbols + 1];

  void set(const int16_t* cdf) {
    for (int i = 0; i < kSymbols; ++i) c[i] = static_cast<uint16_t>(cdf[i]);
    c[kSymbols] = kProbScale;
  }
  uint32_t start(uint32_t s) const { return c[s]; }
  uint32_t freq(uint32_t s) const { return uint32_t{c[s + 1]} - c[s]; }
  // start(s) and freq(s) with one 32-bit load of c[s], c[s + 1].
  void interval(uint32_t s, uint32_t* start, uint32_t* freq) const {
    uint32_t pair;
    std::memcpy(&pair, c + s, 4);
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    pair = pair >> 16 | pair << 16;
#endif
    *start = pair & 0xffff;
    *freq = (pair >> 16) - *start;
  }

  // The symbol whose interval holds slot (< kProbScale): 15 less how many
  // c[i] lie above slot.
  uint32_t find(uint32_t slot) const {
    const int16_t s16 = static_cast<int16_t>(slot);
#if defined(__AVX512BW__) && defined(__AVX512VL__)
    const __mmask16 above = _mm256_cmpgt_epi16_mask(_mm256_load_si256(reinterpret_cast<const __m256i*>(c)), _mm256_set1_epi16(s16));
    return kSymbols - 1 - static_cast<uint32_t>(__builtin_popcount(static_cast<uint32_t>(above)));
#elif defined(__AVX2__)
    const __m256i above = _mm256_cmpgt_epi16(_mm256_load_si256(reinterpret_cast<const __m256i*>(c)), _mm256_set1_epi16(s16));
    return kSymbols - 1 - static_cast<uint32_t>(__builtin_popcount(static_cast<uint32_t>(_mm256_movemask_epi8(above)))) / 2;
#elif defined(__SSE2__)
    const __m128i sv = _mm_set1_epi16(s16);
    const __m128i a0 = _mm_cmpgt_epi16(_mm_load_si128(reinterpret_cast<const __m128i*>(c)), sv);
    const __m128i a1 = _mm_cmpgt_epi16(_mm_load_si128(reinterpret_cast<const __m128i*>(c + 8)), sv);
    const uint32_t bits = static_cast<uint32_t>(_mm_movemask_epi8(_mm_packs_epi16(a0, a1)));
    return kSymbols - 1 - static_cast<uint32_t>(__builtin_popcount(bits));
#else
    uint32_t n = 0;
    for (int i = 0; i < kSymbols; ++i) n += static_cast<int16_t>(c[i]) <= s16;
    return n - 1;  // c[0] = 0 always counts
#endif
  }

  // The decoder's form of find(): 2 (15 - find(slot)), twice how many c[i]
  // lie above slot (0 for the last symbol), one step shorter on its chain;
  // interval_pc() and update_pc() take it.
  uint32_t find_pc(uint32_t slot) const {
#if defined(__AVX2__) && !(defined(__AVX512BW__) && defined(__AVX512VL__))
    const __m256i above = _mm256_cmpgt_epi16(_mm256_load_si256(reinterpret_cast<const __m256i*>(c)),
                                             _mm256_set1_epi16(static_cast<int16_t>(slot)));
    return static_cast<uint32_t>(__builtin_popcount(static_cast<uint32_t>(_mm256_movemask_epi8(above))));
#else
    return 2 * (kSymbols - 1 - find(slot));
#endif
  }
  void interval_pc(uint32_t pc, uint32_t* start, uint32_t* freq) const {
    uint32_t pair;
    std::memcpy(&pair, reinterpret_cast<const char*>(c) + 2 * (kSymbols - 1) - pc, 4);
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    pair = pair >> 16 | pair << 16;
#endif
    *start = pair & 0xffff;
    *freq = (pair >> 16) - *start;
  }
  // update(s, ...) with the target of s given (kPcTargets.of_pc(pc)).
  void update_to(const int16_t* target, int rate) {
#if defined(__AVX2__)
    const __m256i t = _mm256_load_si256(reinterpret_cast<const __m256i*>(target));
    __m256i v = _mm256_load_si256(reinterpret_cast<const __m256i*>(c));
    v = _mm256_add_epi16(v, _mm256_sra_epi16(_mm256_sub_epi16(t, v), _mm_cvtsi32_si128(rate)));
    _mm256_store_si256(reinterpret_cast<__m256i*>(c), v);
#else
    for (int i = 0; i < kSymbols; ++i) c[i] = static_cast<uint16_t>(c[i] + ((target[i] - c[i]) >> rate));
#endif
  }

  // Moves towards "symbol s" by 2^-rate, rate in 1..14.
  void update(uint32_t s, int rate) { update(s, rate, kTargets); }
  // The same with a copy of kTargets (one on the stack needs no register).
  void update(uint32_t s, int rate, const CdfTargets& targets) {
#if defined(__AVX2__)
    const __m256i target = _mm256_load_si256(reinterpret_cast<const __m256i*>(targets.of[s]));
    __m256i v = _mm256_load_si256(reinterpret_cast<const __m256i*>(c));
    v = _mm256_add_epi16(v, _mm256_sra_epi16(_mm256_sub_epi16(target, v), _mm_cvtsi32_si128(rate)));
    _mm256_store_si256(reinterpret_cast<__m256i*>(c), v);
#else
    for (int i = 0; i < kSymbols; ++i) c[i] = static_cast<uint16_t>(c[i] + ((targets.of[s][i] - c[i]) >> rate));
#endif
  }
};

}  // namespace lw::codec
