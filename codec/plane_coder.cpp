// The model, in short (see coefficient_codec.h for the blob format):
//
// Each value v is coded as its magnitude's token (an exponent-like bucket:
// 0, 1, 2, 3-4, 5-8, 9-16, ... 4097-8192, and an escape for larger) with an
// adaptive 16-symbol distribution, followed by raw bits: the magnitude's bits
// below its bucket and the sign. The distribution is picked by the activity
// of the already-coded neighbours, a weighted sum of their magnitudes
//
//        UU
//     UL U  UR         activity = 2 L + 2 U + UL + UR + LL + UU
//  LL L  v
//
// in half-octave classes. Tiles whose magnitudes are mostly below 129 use
// half-octave tokens instead (0, 1, 2, 3, 4, 5-6, 7-8, 9-12, ... 97-128,
// escape): the bit below the top one is then in the token, in context,
// which it is not as a raw bit (0.3-0.7% smaller on the balanced store of
// photographs; see plane_coder.h). In a wavelet detail band the magnitudes cluster
// (edges, texture) while their signs and low bits are nearly random, so this
// is where the information is; it is what EBCOT's significance contexts
// capture, here in a single pass. L and LL count as a magnitude typical of
// their token (3 for 3-4, 6 for 5-8, ...): so the next context is known as
// soon as this token is, before its raw bits, which keeps the decoder's
// loop-carried chain short, and costs about 0.05% in size.
//
// Speed. An adaptive decoder is a chain of dependent steps per value (state
// -> symbol -> next state; symbol -> next context -> its distribution ->
// next symbol), some 25 cycles long. To let the CPU run two chains at once,
// each row is coded from both ends in lockstep: the left half left to right,
// the right half right to left (mirrored, so its "L" is the value to its
// right). One step codes a value of each half, each with its own rANS
// state; both see the whole row above, since the rows go one after another.
// They share the models, so the statistics are learnt from the whole tile;
// a step updates them after both searches. The raw bits of both halves share
// one stream, in step order. Models adapt at a rate that slows with the row
// number (from the priors' first guess to steadier), one rate per row, which
// costs nothing per value. (Four chains, quarters of a row, were tried: no
// faster on an AVX-512 Zen core, whose decoder loop is bound by instructions
// rather than by the chains' latency, and 0.7% larger for the contexts lost
// where the inner quarters start.)
//
// The encoder is branch-free per value but for escapes (a mispredicted
// "is it zero?" cost it a third of its time): zero takes no raw bits through
// the same table lookups as every other token, and the bit writer stores
// 8 bytes unconditionally; its rANS symbols go through a raw pointer, and
// the two streams are coded backwards in one interleaved loop.
//
// Neighbour magnitudes count at most 2^14 - 1 (kMagnitudeCap), which keeps
// the activity-to-class table one direct lookup.
#include "codec/plane_coder.h"

#include <algorithm>
#include <cstring>
#include <vector>

#include "codec/adaptive_cdf.h"
#include "codec/fine_token_priors.h"
#include "codec/token_priors.h"

namespace lw::codec {
namespace {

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
      of[a] = static_cast<uint8_t>(h < kClasses ? h : kClasses - 1);
    }
  }
};
constexpr ClassTable kClassOf;
inline uint32_t activity_class(uint32_t a) { return kClassOf.of[a]; }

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
constexpr TokenTables kToken(TokenSet::kOctaves);
constexpr TokenTables kFineToken(TokenSet::kHalfOctaves);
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
constexpr FineSymbols kFineSymbol;

// The coder's state for one plane. It holds copies of the small tables as
// well: on the stack they are addressed without a register of their own.
struct Models {
  AdaptiveCdf tokens[kClasses];
  AdaptiveCdf escape;  // the rare huge magnitudes (see encode_value())
  TokenTables token;
  CdfTargets targets = kTargets;
  bool fine;  // TokenSet::kHalfOctaves

  AdaptiveCdf& model(uint32_t activity) { return tokens[activity_class(activity)]; }

  explicit Models(TokenSet set)
      : token(set == TokenSet::kOctaves ? kToken : kFineToken), fine(set == TokenSet::kHalfOctaves) {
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
  // The buffers are per thread, so that a warm thread allocates nothing.
  explicit MagnitudeRows(int w) : w_(w), store_(store_buffer()), above_(above_buffer()) {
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
  static std::vector<uint16_t>& store_buffer() {
    thread_local std::vector<uint16_t> b;
    return b;
  }
  static std::vector<uint32_t>& above_buffer() {
    thread_local std::vector<uint32_t> b;
    return b;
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

// --- encoding ---------------------------------------------------------------

// Codes v's token (and escape) with the current models, and its raw bits.
// Returns the token symbol; the caller makes its model update.
// Where a hot loop puts its rANS symbols (see RansEncoder::open()).
struct SymbolOut {
  uint32_t* p;
  void put(uint32_t start, uint32_t freq) { *p++ = start << 16 | freq; }
};

// Escapes: octaves code token - 15 (0..17; 15 and above as 15 and 2 raw
// bits), then m's bits below its top one; half-octaves code m - 128 the
// same way, as its octave token - 1 (0..31; 15 and above as 15 and 5 raw
// bits).
void encode_fine_escape(uint32_t m, uint32_t sign, Models& models, SymbolOut* rans, BitWriter* bits) {
  const uint32_t r = m - kFineEscape;  // >= 1
  const int t = token_of(r);           // 1..32
  const int e = t - 1;
  const int esym = std::min(e, AdaptiveCdf::kSymbols - 1);
  rans->put(models.escape.start(esym), models.escape.freq(esym));
  models.escape.update(esym, kEscapeRate);
  if (esym == AdaptiveCdf::kSymbols - 1) bits->put(static_cast<uint32_t>(e - esym), 5);
  if (t == 1) {
    bits->put(sign, 1);
    return;
  }
  const int n = t - 2;
  bits->put(((r - 1) - (uint32_t{1} << n)) << 1 | sign, n + 1);
}

inline int encode_value(int32_t v, const AdaptiveCdf& model, Models& models, SymbolOut* rans, BitWriter* bits) {
  const uint32_t m = magnitude(v);
  const int t = models.fine ? kFineSymbol.of[std::min(m, kFineEscape + 1)] : token_of(m);
  const int symbol = std::min(t, kEscapeToken);
  uint32_t start, freq;
  model.interval(static_cast<uint32_t>(symbol), &start, &freq);
  rans->put(start, freq);
  const uint32_t sign = v < 0 ? 1u : 0u;
  if (__builtin_expect(t >= kEscapeToken, 0)) {
    if (models.fine) {
      encode_fine_escape(m, sign, models, rans, bits);
      return symbol;
    }
    const int e = t - kEscapeToken;  // 0..17
    const int esym = std::min(e, AdaptiveCdf::kSymbols - 1);
    rans->put(models.escape.start(esym), models.escape.freq(esym));
    models.escape.update(esym, kEscapeRate);
    if (esym == AdaptiveCdf::kSymbols - 1) bits->put(static_cast<uint32_t>(e - esym), 2);
    // The bits of m - 1 below its top bit, then the sign.
    const int n = t - 2;
    bits->put(((m - 1) - (uint32_t{1} << n)) << 1 | sign, n + 1);
    return symbol;
  }
  // Branch-free: the bits of m - 1 below its top bit (none for tokens 1 and
  // 2), then the sign; nothing for zero.
  bits->put((m - models.token.base[symbol]) << 1 | sign, models.token.raw_bits[symbol]);
  return symbol;
}

// --- decoding ---------------------------------------------------------------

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

void count_contexts(const int32_t* v, int w, int h, std::ptrdiff_t stride, uint64_t (*counts)[16]) {
  const int w_left = (w + 1) / 2;
  MagnitudeRows rows(w);
  for (int y = 0; y < h; ++y, rows.next_row()) {
    rows.start_row();
    const int32_t* row = v + y * stride;
    uint16_t* cur = rows.cur();
    uint32_t left = 0, left2 = 0;
    for (int x = 0; x < w_left; ++x) {  // the left half, rightwards
      const uint32_t m = magnitude(row[x]);
      const uint32_t s = static_cast<uint32_t>(std::min(token_of(m), kEscapeToken));
      ++counts[activity_class(rows.above()[x] + 2 * left + left2)][s];
      left2 = left;
      left = token_magnitude(s);
      cur[x] = capped(m);
    }
    left = left2 = 0;
    for (int x = w - 1; x >= w_left; --x) {  // the right half, leftwards
      const uint32_t m = magnitude(row[x]);
      const uint32_t s = static_cast<uint32_t>(std::min(token_of(m), kEscapeToken));
      ++counts[activity_class(rows.above()[x] + 2 * left + left2)][s];
      left2 = left;
      left = token_magnitude(s);
      cur[x] = capped(m);
    }
  }
}

TokenSet choose_token_set(const int32_t* v, int w, int h, std::ptrdiff_t stride) {
  size_t escapes = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) escapes += magnitude(v[y * stride + x]) > kFineEscape;
  return escapes * kFineEscapeShare <= static_cast<size_t>(w) * h ? TokenSet::kHalfOctaves : TokenSet::kOctaves;
}

void encode_plane(const int32_t* v, int w, int h, std::ptrdiff_t stride, TokenSet set, RansEncoder* left_rans,
                  RansEncoder* right_rans, BitWriter* bits_io) {
  const int w_left = (w + 1) / 2, w_right = w - w_left;
  Models models(set);
  MagnitudeRows rows(w);
  BitWriter bits = *bits_io;  // a local, so that its state can stay in registers
  for (int y = 0; y < h; ++y, rows.next_row()) {
    rows.start_row();
    const int rate = adaptation_rate(y * w);
    const int32_t* const row = v + y * stride;
    const uint32_t* const above = rows.above();
    uint16_t* const cur = rows.cur();
    // At most 2 symbols a value (token, escape).
    SymbolOut out_a{left_rans->open(2 * static_cast<size_t>(w_left))};
    SymbolOut out_b{w_right > 0 ? right_rans->open(2 * static_cast<size_t>(w_right)) : nullptr};
    uint32_t la = 0, la2 = 0, lb = 0, lb2 = 0;  // the halves' L and LL
    for (int xa = 0; xa < w_right; ++xa) {
      const int xb = w - 1 - xa;
      AdaptiveCdf& ma = models.model(above[xa] + 2 * la + la2);
      const int sa = encode_value(row[xa], ma, models, &out_a, &bits);
      cur[xa] = capped(magnitude(row[xa]));
      la2 = la;
      la = models.token.neighbour[sa];
      AdaptiveCdf& mb = models.model(above[xb] + 2 * lb + lb2);
      const int sb = encode_value(row[xb], mb, models, &out_b, &bits);
      cur[xb] = capped(magnitude(row[xb]));
      lb2 = lb;
      lb = models.token.neighbour[sb];
      ma.update(sa, rate, models.targets);  // after both searches, as the decoder
      mb.update(sb, rate, models.targets);
    }
    if (w_left > w_right) {  // odd width: the middle value, in the left half
      const int xa = w_left - 1;
      AdaptiveCdf& ma = models.model(above[xa] + 2 * la + la2);
      const int sa = encode_value(row[xa], ma, models, &out_a, &bits);
      cur[xa] = capped(magnitude(row[xa]));
      ma.update(sa, rate, models.targets);
    }
    left_rans->close(out_a.p);
    if (w_right > 0) right_rans->close(out_b.p);
  }
  *bits_io = bits;
}

bool decode_plane(TokenSet set, RansDecoder* left_io, RansDecoder* right_io, BitReader* bits_io, int w, int h,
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
