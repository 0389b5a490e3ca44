#include "codec/sign_coder.h"

namespace lw::codec {
namespace {

// P(negative) in kProbScale units, kept inside [kMinP, kProbScale - kMinP].
constexpr uint32_t kMinP = 64;
constexpr int kRate = 5;
constexpr int kContexts = 9;

inline int sign3(int32_t v) { return (v > 0) - (v < 0) + 1; }  // 0, 1, 2 for -, 0, +

inline void update(uint32_t* p, bool negative) {
  if (negative)
    *p += (kProbScale - kMinP - *p) >> kRate;
  else
    *p -= (*p - kMinP) >> kRate;
}

// -log2(i / 256) in 1/256 bit units, i = 1..256.
struct CostTable {
  uint16_t of[257];
  constexpr CostTable() : of() {
    // log2 by bits: 8 - log2(i), with 16 fractional bits computed by squaring.
    for (int i = 1; i <= 256; ++i) {
      uint64_t x = static_cast<uint64_t>(i) << 16;  // i in 16.16
      int ip = 0;
      while (x >= (uint64_t{2} << 16)) {
        x >>= 1;
        ++ip;
      }
      uint32_t frac = 0;
      for (int b = 7; b >= 0; --b) {
        x = (x * x) >> 16;
        if (x >= (uint64_t{2} << 16)) {
          x >>= 1;
          frac |= 1u << b;
        }
      }
      of[i] = static_cast<uint16_t>(8 * 256 - (ip * 256 + static_cast<int>(frac)));
    }
    of[0] = of[1];
  }
};
constexpr CostTable kCost;

}  // namespace

uint64_t encode_signs(const int32_t* v, int w, int h, std::ptrdiff_t stride, RansEncoder* rans) {
  uint32_t p[kContexts];
  for (uint32_t& q : p) q = kProbScale / 2;
  uint64_t cost = 0;
  for (int y = 0; y < h; ++y) {
    const int32_t* row = v + y * stride;
    const int32_t* up = y > 0 ? row - stride : nullptr;
    for (int x = 0; x < w; ++x) {
      if (row[x] == 0) continue;
      const int k = 3 * (x > 0 ? sign3(row[x - 1]) : 1) + (up ? sign3(up[x]) : 1);
      const bool negative = row[x] < 0;
      const uint32_t start = negative ? 0 : p[k], freq = negative ? p[k] : kProbScale - p[k];
      rans->put(start, freq);
      cost += kCost.of[(freq + 64) >> 7];
      update(&p[k], negative);
    }
  }
  return cost;
}

bool decode_signs(RansDecoder* rans_io, int w, int h, int32_t* out, std::ptrdiff_t stride) {
  RansDecoder rans = *rans_io;
  uint32_t p[kContexts];
  for (uint32_t& q : p) q = kProbScale / 2;
  for (int y = 0; y < h; ++y) {
    if (rans.overrun()) return false;  // a row reads at most kRansReadAhead(w) bytes
    int32_t* row = out + y * stride;
    const int32_t* up = y > 0 ? row - stride : nullptr;
    for (int x = 0; x < w; ++x) {
      if (row[x] == 0) continue;
      const int k = 3 * (x > 0 ? sign3(row[x - 1]) : 1) + (up ? sign3(up[x]) : 1);
      const bool negative = rans.slot() < p[k];
      rans.advance(negative ? 0 : p[k], negative ? p[k] : kProbScale - p[k]);
      if (negative) row[x] = static_cast<int32_t>(0u - static_cast<uint32_t>(row[x]));
      update(&p[k], negative);
    }
  }
  *rans_io = rans;
  return !rans.overrun();
}

}  // namespace lw::codec
