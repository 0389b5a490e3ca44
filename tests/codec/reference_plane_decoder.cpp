// The plane decoder as main had it before the two-pass decoder (commit
// 41f7e88's decode_plane(), verbatim but for its name): one pass per row,
// each value's token and raw bits together. Kept for the tests only, which
// check that the fast decoder reads every stream, valid or damaged, into
// exactly what this one does.
#include "tests/codec/reference_plane_decoder.h"

#include <algorithm>

#include "codec/plane_model.h"

namespace lw::codec {
namespace {

using namespace plane;  // NOLINT: the model's names

// A magnitude above 8192: its token (15..32) from the escape model and 2 raw
// bits, then its low bits and sign. Returns false for a token no magnitude has.
bool decode_escape(Models& models, RansDecoder& rans, BitReader& bits, int32_t* value, uint32_t* magnitude) {
  AdaptiveCdf& model = models.escape;
  uint32_t e = model.find(rans.slot());
  rans.advance(model.start(e), model.freq(e));
  model.update(e, kEscapeRate);
  if (models.fine) {  // m - 128 as its octave token - 1 (see encode_fine_escape())
    if (e == AdaptiveCdf::kSymbols - 1) e += bits.get(5);
    const int t = static_cast<int>(e) + 1;
    if (t > 32) return false;
    uint32_t r = 1, b;
    if (t == 1) {
      b = bits.get(1);
    } else {
      const int n = t - 2;
      b = bits.get(n + 1);
      r = 1u + (uint32_t{1} << n) + (b >> 1);
    }
    if (r > 0x80000000u - kFineEscape) return false;
    const uint32_t m = r + kFineEscape;
    if (m == 0x80000000u && !(b & 1)) return false;
    *value = static_cast<int32_t>(b & 1 ? 0u - m : m);
    *magnitude = m;
    return true;
  }
  if (e == AdaptiveCdf::kSymbols - 1) e += bits.get(2);
  const int t = kEscapeToken + static_cast<int>(e);
  if (t > 32) return false;
  const int n = t - 2;
  const uint32_t b = bits.get(n + 1);
  const uint32_t m = 1u + (uint32_t{1} << n) + (b >> 1);
  if (m == 0x80000000u && !(b & 1)) return false;  // +2^31 is no int32; -2^31 is
  *value = static_cast<int32_t>(b & 1 ? 0u - m : m);
  *magnitude = m;
  return true;
}

struct Decoded {
  uint32_t symbol;     // for the model update
  uint16_t magnitude;  // capped, for the neighbourhood
};

// Decodes one value with `model`. The caller has made sure (hold()) that
// the bit reader holds kMaxTokenRawBits bits.
__attribute__((always_inline)) inline Decoded decode_value(const AdaptiveCdf& model, Models& models,
                                                           RansDecoder& rans, BitReader& bits, int32_t* value,
                                                           bool* valid) {
  const uint32_t symbol = model.find(rans.slot());
  uint32_t start, freq;
  model.interval(symbol, &start, &freq);
  rans.advance(start, freq);
  if (symbol == kEscapeToken) {  // rare
    // Through copies, so that rans and bits themselves never have their
    // address taken and can stay in registers.
    RansDecoder r = rans;
    BitReader b = bits;
    uint32_t m = 0;
    *valid &= decode_escape(models, r, b, value, &m);
    b.hold();  // what the caller made sure of, for the value after this one
    rans = r;
    bits = b;
    return {symbol, capped(m)};
  }
  // Branch-free: zero reads no bits and gives 0; the low bit read is the sign.
  const uint32_t b = bits.get_held(models.token.raw_bits[symbol]);
  const uint32_t m = models.token.base[symbol] + (b >> 1);
  const uint32_t negate = 0u - (b & 1);
  *value = static_cast<int32_t>((m ^ negate) - negate);
  return {symbol, static_cast<uint16_t>(m)};  // below the cap
}

}  // namespace

bool decode_plane_reference(TokenSet set, RansDecoder* left_io, RansDecoder* right_io, BitReader* bits_io, int w, int h,
                  int rows_wanted, int32_t* out, std::ptrdiff_t stride) {
  h = std::min(h, rows_wanted);
  const int w_left = (w + 1) / 2, w_right = w - w_left;
  // Plain locals throughout, so that the compiler keeps the loop's state in
  // registers (it cannot for objects behind pointers that `out` might alias).
  RansDecoder left_rans = *left_io;
  RansDecoder right_rans = w_right > 0 ? *right_io : *left_io;
  BitReader bits = *bits_io;
  Models models(set);
  MagnitudeRows rows(w);
  bool valid = true;
  for (int y = 0; y < h; ++y, rows.next_row()) {
    // The decoders read unchecked within a row (a row reads at most
    // kRansReadAhead(w) bytes of each rANS stream and kMaxRowRawBits(w) raw
    // bits), so check here that they are still inside their data.
    if (left_rans.overrun() || right_rans.overrun() || bits.overrun()) return false;
    rows.start_row();
    const int rate = adaptation_rate(y * w);
    int32_t* const row = out + y * stride;
    const uint32_t* const above = rows.above();
    uint16_t* const cur = rows.cur();
    uint32_t la = 0, la2 = 0, lb = 0, lb2 = 0;  // the halves' L and LL (the right half's is mirrored)
    for (int xa = 0; xa < w_right; ++xa) {  // both halves
      const int xb = w - 1 - xa;
      bits.hold();  // >= 56 bits, 2 * kMaxTokenRawBits needed
      AdaptiveCdf& ma = models.model(above[xa] + 2 * la + la2);
      const Decoded a = decode_value(ma, models, left_rans, bits, &row[xa], &valid);
      cur[xa] = a.magnitude;
      la2 = la;
      la = models.token.neighbour[a.symbol];
      AdaptiveCdf& mb = models.model(above[xb] + 2 * lb + lb2);
      const Decoded b = decode_value(mb, models, right_rans, bits, &row[xb], &valid);
      cur[xb] = b.magnitude;
      lb2 = lb;
      lb = models.token.neighbour[b.symbol];
      ma.update(a.symbol, rate, models.targets);
      mb.update(b.symbol, rate, models.targets);
    }
    if (w_left > w_right) {  // odd width: the middle value, in the left half
      const int xa = w_left - 1;
      bits.hold();
      AdaptiveCdf& ma = models.model(above[xa] + 2 * la + la2);
      const Decoded a = decode_value(ma, models, left_rans, bits, &row[xa], &valid);
      cur[xa] = a.magnitude;
      ma.update(a.symbol, rate, models.targets);
    }
  }
  *left_io = left_rans;
  if (w_right > 0) *right_io = right_rans;
  *bits_io = bits;
  return valid;
}


}  // namespace lw::codec
