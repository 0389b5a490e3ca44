// The encoder's estimate and the decoder run branch-free per value, zeros
// included (a zero's step is rANS's identity, start 0 and frequency
// kProbScale, and leaves its model as it was): whether a value is zero is a
// coin toss in detail bands, and a mispredicted branch on it cost the
// decoder more than the coding itself.
#include "codec/sign_coder.h"

namespace lw::codec {
namespace {

// P(negative) in kProbScale units, kept inside [kMinP, kProbScale - kMinP].
constexpr uint32_t kMinP = 64;
constexpr int kRate = 5;
constexpr int kContexts = 9;

inline uint32_t sign3(int32_t v) { return static_cast<uint32_t>((v > 0) - (v < 0) + 1); }  // 0, 1, 2 for -, 0, +

// The model after a sign: towards negative or positive by 2^-kRate.
inline uint32_t updated(uint32_t p, bool negative) {
  return negative ? p + ((kProbScale - kMinP - p) >> kRate) : p - ((p - kMinP) >> kRate);
}

// -log2(i / 256) in 1/256 bit units, i = 1..256 (index 0 as 1).
struct CostTable {
  uint16_t of[257];
  constexpr CostTable() : of() {
    for (int i = 1; i <= 256; ++i) {
      uint64_t x = static_cast<uint64_t>(i) << 16;  // i in 16.16, normalised to [1, 2)
      int ip = 0;
      while (x >= (uint64_t{2} << 16)) {
        x >>= 1;
        ++ip;
      }
      uint32_t frac = 0;  // the fraction's bits, by squaring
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

uint64_t estimate_signs(const int32_t* v, int w, int h, std::ptrdiff_t stride, size_t* nonzero) {
  uint32_t p[kContexts];
  for (uint32_t& q : p) q = kProbScale / 2;
  uint64_t cost = 0;
  size_t n = 0;
  for (int y = 0; y < h; ++y) {
    const int32_t* row = v + y * stride;
    const int32_t* up = y > 0 ? row - stride : row;  // the first row: "0" above
    const uint32_t up_mask = y > 0 ? ~0u : 0u;
    uint32_t left = 1;
    for (int x = 0; x < w; ++x) {
      const int32_t value = row[x];
      const uint32_t k = 3 * left + (up_mask ? sign3(up[x]) : 1);
      const bool nz = value != 0, negative = value < 0;
      const uint32_t pk = p[k];
      const uint32_t freq = negative ? pk : kProbScale - pk;
      cost += nz ? kCost.of[(freq + 64) >> 7] : 0;
      n += nz;
      p[k] = nz ? updated(pk, negative) : pk;
      left = sign3(value);
    }
  }
  *nonzero = n;
  return cost;
}

void encode_signs(const int32_t* v, int w, int h, std::ptrdiff_t stride, RansEncoder* rans) {
  uint32_t p[kContexts];
  for (uint32_t& q : p) q = kProbScale / 2;
  for (int y = 0; y < h; ++y) {
    const int32_t* row = v + y * stride;
    const int32_t* up = y > 0 ? row - stride : nullptr;
    for (int x = 0; x < w; ++x) {
      if (row[x] == 0) continue;
      const uint32_t k = 3 * (x > 0 ? sign3(row[x - 1]) : 1) + (up ? sign3(up[x]) : 1);
      const bool negative = row[x] < 0;
      rans->put(negative ? 0 : p[k], negative ? p[k] : kProbScale - p[k]);
      p[k] = updated(p[k], negative);
    }
  }
}

bool decode_signs(RansDecoder* rans_io, int w, int h, int32_t* out, std::ptrdiff_t stride) {
  RansDecoder rans = *rans_io;
  uint32_t p[kContexts];
  for (uint32_t& q : p) q = kProbScale / 2;
  for (int y = 0; y < h; ++y) {
    if (rans.overrun()) return false;  // a row reads at most kRansReadAhead(w) bytes
    int32_t* row = out + y * stride;
    const int32_t* up = y > 0 ? row - stride : row;
    const bool first = y == 0;
    uint32_t left = 1;
    for (int x = 0; x < w; ++x) {
      const int32_t m = row[x];  // a magnitude, 0 .. 2^31 - 1
      const uint32_t k = 3 * left + (first ? 1 : sign3(up[x]));
      const uint32_t pk = p[k];
      const bool nz = m != 0;
      const bool negative = nz && rans.slot() < pk;
      // A zero: start 0, frequency kProbScale, which leaves the state as it is.
      const uint32_t start = nz && !negative ? pk : 0;
      const uint32_t freq = !nz ? kProbScale : negative ? pk : kProbScale - pk;
      rans.advance(start, freq);
      const int32_t value = negative ? static_cast<int32_t>(0u - static_cast<uint32_t>(m)) : m;
      row[x] = value;
      p[k] = nz ? updated(pk, negative) : pk;
      left = sign3(value);
    }
  }
  *rans_io = rans;
  return !rans.overrun();
}

}  // namespace lw::codec
