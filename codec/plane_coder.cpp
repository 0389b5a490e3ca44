// The model, in short (see coefficient_codec.h for the blob format):
//
// Each value v is coded as its magnitude's token (an exponent-like bucket:
// 0, 1, 2, 3-4, 5-8, 9-16, ... 4097-8192, and an escape for larger) with an
// adaptive 16-symbol distribution, followed by raw bits: the magnitude's bits
// below its bucket and the sign. The distribution is picked by the activity
// of the already-coded neighbours, a weighted sum of their tokens (roughly,
// of their log-magnitudes)
//
//        UU
//     UL U  UR         activity = 2 L + 2 U + UL + UR + LL + UU
//  LL L  v
//
// In a wavelet detail band the magnitudes cluster (edges, texture) while
// their signs and low bits are nearly random, so this is where the
// information is; it is what EBCOT's significance contexts capture, here in
// a single pass. Tokens rather than magnitudes make the context of the next
// value known as soon as this value's token is decoded.
//
// Speed: an adaptive decoder is a chain of dependent steps per value (state
// -> symbol -> next state; symbol -> next context -> its distribution ->
// next symbol; symbol -> model update -> next search of that model), each
// some 25 cycles long. To let the CPU overlap two chains the plane is coded
// as two halves in lockstep, the top rows [0, ceil(h/2)) and the rest: one
// step codes a value of each, with its own rANS state and its own
// neighbourhood (the bottom half's first row sees no rows above), but the
// same models, so the statistics are learnt from the whole tile. A step's two
// model updates come after both searches, so neither half waits for the
// other's update. The raw bits of both halves share one stream, in step order.
#include "codec/plane_coder.h"

#include <algorithm>
#include <cstring>
#include <vector>

#include "codec/adaptive_cdf.h"
#include "codec/token_priors.h"

namespace lw::codec {
namespace {

constexpr int kEscapeToken = AdaptiveCdf::kSymbols - 1;  // tokens >= 15 escape
constexpr int kPad = 2;                                   // zero columns each side of a row

inline int bit_length(uint32_t x) { return x == 0 ? 0 : 32 - __builtin_clz(x); }

inline uint32_t magnitude(int32_t v) { return v < 0 ? 0u - static_cast<uint32_t>(v) : static_cast<uint32_t>(v); }

// 0 for 0, 1 for 1, then 1 + bit_length(m - 1): 2, 3-4, 5-8, ... up to 32.
inline int token_of(uint32_t m) { return m == 0 ? 0 : 1 + bit_length(m - 1); }

// Activity (0..8*15) to class: one class per step where tiles spend most of
// their values, coarser above.
struct ClassTable {
  uint8_t of[kMaxActivity + 1];
  constexpr ClassTable() : of() {
    for (int a = 0; a <= kMaxActivity; ++a) of[a] = static_cast<uint8_t>(a < 24 ? a : std::min(24 + (a - 24) / 4, kClasses - 1));
  }
};
constexpr ClassTable kClassOf;

// How fast a class adapts, by how many values it has coded (saturating at
// 255): fast while it knows little (the prior is only a guess), then steadier.
struct RateTable {
  uint8_t of[256];
  constexpr RateTable() : of() {
    for (int n = 0; n < 256; ++n) of[n] = static_cast<uint8_t>(n < 12 ? 4 : n < 48 ? 5 : n < 160 ? 6 : 7);
  }
};
constexpr RateTable kRateOf;

// For tokens 0..14: raw bits after the token (the magnitude's low bits and
// the sign; none for zero), and the smallest magnitude of the token.
struct TokenTables {
  uint8_t raw_bits[kEscapeToken];
  uint32_t base[kEscapeToken];
  constexpr TokenTables() : raw_bits(), base() {
    for (int t = 0; t < kEscapeToken; ++t) {
      raw_bits[t] = static_cast<uint8_t>(t == 0 ? 0 : t < 2 ? 1 : t - 1);
      base[t] = t < 2 ? t : 1 + (1u << (t - 2));
    }
  }
};
constexpr TokenTables kToken;

struct Models {
  AdaptiveCdf tokens[kClasses];
  AdaptiveCdf escape;  // token - 15 for the rare huge magnitudes
  uint8_t seen[kClasses + 1];

  Models() {
    for (int k = 0; k < kClasses; ++k) tokens[k].set(kTokenPriors[k]);
    int16_t uniform[AdaptiveCdf::kSymbols];
    for (int i = 0; i < AdaptiveCdf::kSymbols; ++i) uniform[i] = static_cast<int16_t>(i * (kProbScale / 16));
    escape.set(uniform);
    std::fill(std::begin(seen), std::end(seen), 0);
  }
  // The rate for class k (kClasses: the escape model), counting this use.
  int rate(int k) {
    const int r = kRateOf.of[seen[k]];
    seen[k] = static_cast<uint8_t>(seen[k] + (seen[k] != 255));
    return r;
  }
};

// The class of the value at column x from the tokens of its neighbours: the
// two to its left, and the rows above.
inline int class_of(uint32_t left, uint32_t left2, const uint8_t* up, const uint8_t* up2, int x) {
  return kClassOf.of[2 * left + left2 + 2u * up[x] + up[x - 1] + up[x + 1] + up2[x]];
}

// Three rows of neighbour tokens (capped at 15), padded with zeros so the
// neighbourhood needs no edge tests.
class TokenRows {
 public:
  explicit TokenRows(int w) {
    const size_t row = static_cast<size_t>(w) + 2 * kPad;
    store_.assign(3 * row, 0);
    up2_ = store_.data() + kPad;
    up_ = up2_ + row;
    cur_ = up_ + row;
  }
  // The class of the value at column x, given the two to its left.
  int context(int x, uint32_t left, uint32_t left2) const { return class_of(left, left2, up_, up2_, x); }
  void set(int x, int t) { cur_[x] = static_cast<uint8_t>(t); }
  void next_row() {
    uint8_t* t = up2_;
    up2_ = up_;
    up_ = cur_;
    cur_ = t;  // its padding is still zero; its body is written before it is read
  }

 private:
  std::vector<uint8_t> store_;
  uint8_t* up2_;
  uint8_t* up_;
  uint8_t* cur_;
};

// One half of the plane on its way through: where its rows are and what its
// neighbourhood holds.
template <class Value>
struct Half {
  Value* row;  // current row
  std::ptrdiff_t stride;
  TokenRows tokens;
  uint32_t left = 0, left2 = 0;  // tokens of the two values before this one

  Half(Value* first_row, std::ptrdiff_t stride_, int w) : row(first_row), stride(stride_), tokens(w) {}
  int context(int x) const { return tokens.context(x, left, left2); }
  void coded(int x, int symbol) {
    left2 = left;
    left = static_cast<uint32_t>(symbol);
    tokens.set(x, symbol);
  }
  void next_row() {
    row += stride;
    tokens.next_row();
    left = left2 = 0;
  }
};

// --- encoding ---------------------------------------------------------------

// Codes v's token (escape included) with the current models and its raw
// bits; returns the symbol whose model update the caller makes.
inline int encode_value(int32_t v, int k, Models& models, RansEncoder* rans, BitWriter* bits) {
  const uint32_t m = magnitude(v);
  const int t = token_of(m);
  const int symbol = std::min(t, kEscapeToken);
  const AdaptiveCdf& model = models.tokens[k];
  rans->put(model.start(symbol), model.freq(symbol));
  if (t == 0) return symbol;
  if (t >= kEscapeToken) {
    const int e = t - kEscapeToken;  // 0..17
    const int esym = std::min(e, AdaptiveCdf::kSymbols - 1);
    rans->put(models.escape.start(esym), models.escape.freq(esym));
    models.escape.update(esym, models.rate(kClasses));
    if (esym == AdaptiveCdf::kSymbols - 1) bits->put(static_cast<uint32_t>(e - esym), 2);
  }
  // The bits of m - 1 below its top bit (none for tokens 1 and 2), then the sign.
  const int n = std::max(t - 2, 0);
  const uint32_t low = t >= 2 ? (m - 1) - (uint32_t{1} << n) : 0;
  bits->put(low << 1 | (v < 0 ? 1u : 0u), n + 1);
  return symbol;
}

// --- decoding ---------------------------------------------------------------

// A magnitude above 8192: its token (15..32) from the escape model and 2 raw
// bits, then its low bits and sign. Returns false for a token no magnitude has.
bool decode_escape(Models& models, RansDecoder& rans, BitReader& bits, int32_t* value) {
  AdaptiveCdf& model = models.escape;
  int e = model.find(rans.slot());
  rans.advance(model.start(e), model.freq(e));
  model.update(e, models.rate(kClasses));
  if (e == AdaptiveCdf::kSymbols - 1) e += static_cast<int>(bits.get(2));
  const int t = kEscapeToken + e;
  if (t > 32) return false;
  const int n = t - 2;
  const uint32_t b = bits.get(n + 1);
  const uint32_t m = 1u + (uint32_t{1} << n) + (b >> 1);
  if (m == 0x80000000u && !(b & 1)) return false;  // +2^31 is no int32; -2^31 is
  *value = static_cast<int32_t>(b & 1 ? 0u - m : m);
  return true;
}

// Decodes one value with class k; returns its symbol.
__attribute__((always_inline)) inline int decode_value(int k, Models& models, RansDecoder& rans, BitReader& bits,
                                                       int32_t* value, bool* valid) {
  const AdaptiveCdf& model = models.tokens[k];
  const int symbol = model.find(rans.slot());
  rans.advance(model.start(symbol), model.freq(symbol));
  if (symbol == kEscapeToken) {  // rare
    // Through copies, so that rans and bits themselves never have their
    // address taken and can stay in registers.
    RansDecoder r = rans;
    BitReader b = bits;
    *valid &= decode_escape(models, r, b, value);
    rans = r;
    bits = b;
    return symbol;
  }
  // Branch-free: zero reads no bits and gives 0; the low bit read is the sign.
  const uint32_t b = bits.get(kToken.raw_bits[symbol]);
  const uint32_t m = kToken.base[symbol] + (b >> 1);
  const uint32_t negate = 0u - (b & 1);
  *value = static_cast<int32_t>((m ^ negate) - negate);
  return symbol;
}

}  // namespace

void count_contexts(const int32_t* v, int w, int h, std::ptrdiff_t stride, uint64_t (*counts)[16]) {
  const int h_top = (h + 1) / 2;
  for (int part = 0; part < 2; ++part) {
    const int y0 = part == 0 ? 0 : h_top, y1 = part == 0 ? h_top : h;
    Half<const int32_t> half(v + y0 * stride, stride, w);
    for (int y = y0; y < y1; ++y, half.next_row())
      for (int x = 0; x < w; ++x) {
        const int symbol = std::min(token_of(magnitude(half.row[x])), kEscapeToken);
        ++counts[half.context(x)][symbol];
        half.coded(x, symbol);
      }
  }
}

void encode_plane(const int32_t* v, int w, int h, std::ptrdiff_t stride, RansEncoder* top_rans,
                  RansEncoder* bottom_rans, BitWriter* bits) {
  const int h_top = (h + 1) / 2, h_bottom = h - h_top;
  Models models;
  Half<const int32_t> top(v, stride, w), bottom(v + h_top * stride, stride, w);
  for (int y = 0; y < h_top; ++y, top.next_row(), bottom.next_row()) {
    const bool both = y < h_bottom;
    for (int x = 0; x < w; ++x) {
      const int ka = top.context(x);
      const int sa = encode_value(top.row[x], ka, models, top_rans, bits);
      top.coded(x, sa);
      if (both) {
        const int kb = bottom.context(x);
        const int sb = encode_value(bottom.row[x], kb, models, bottom_rans, bits);
        bottom.coded(x, sb);
        models.tokens[ka].update(sa, models.rate(ka));
        models.tokens[kb].update(sb, models.rate(kb));
      } else {
        models.tokens[ka].update(sa, models.rate(ka));
      }
    }
  }
}

bool decode_plane(RansDecoder* top_io, RansDecoder* bottom_io, BitReader* bits_io, int w, int h, int32_t* out,
                  std::ptrdiff_t stride) {
  const int h_top = (h + 1) / 2, h_bottom = h - h_top;
  // Plain locals throughout (no Half objects, copies of the decoders), so
  // that the compiler keeps the loop's state in registers.
  RansDecoder top_rans = *top_io;
  RansDecoder bottom_rans = h_bottom > 0 ? *bottom_io : *top_io;
  BitReader bits = *bits_io;
  Models models;
  TokenRows top_tokens(w), bottom_tokens(w);
  bool valid = true;
  for (int y = 0; y < h_top; ++y, top_tokens.next_row(), bottom_tokens.next_row()) {
    // The decoders read unchecked within a row (a row of values reads at
    // most kRansReadAhead(w) bytes of each rANS stream and 2 * 33 * w raw
    // bits), so check here that they are still inside their data.
    if (top_rans.overrun() || bottom_rans.overrun() || bits.overrun()) return false;
    int32_t* const top_row = out + y * stride;
    const uint8_t* const top_up = top_tokens.up();
    const uint8_t* const top_up2 = top_tokens.up2();
    uint8_t* const top_cur = top_tokens.cur();
    uint32_t top_left = 0, top_left2 = 0;
    if (y < h_bottom) {
      int32_t* const bottom_row = out + (h_top + y) * stride;
      const uint8_t* const bottom_up = bottom_tokens.up();
      const uint8_t* const bottom_up2 = bottom_tokens.up2();
      uint8_t* const bottom_cur = bottom_tokens.cur();
      uint32_t bottom_left = 0, bottom_left2 = 0;
      for (int x = 0; x < w; ++x) {
        const int ka = class_of(top_left, top_left2, top_up, top_up2, x);
        const int sa = decode_value(ka, models, top_rans, bits, &top_row[x], &valid);
        const int kb = class_of(bottom_left, bottom_left2, bottom_up, bottom_up2, x);
        const int sb = decode_value(kb, models, bottom_rans, bits, &bottom_row[x], &valid);
        top_left2 = top_left;
        top_left = static_cast<uint32_t>(sa);
        top_cur[x] = static_cast<uint8_t>(sa);
        bottom_left2 = bottom_left;
        bottom_left = static_cast<uint32_t>(sb);
        bottom_cur[x] = static_cast<uint8_t>(sb);
        models.tokens[ka].update(sa, models.rate(ka));
        models.tokens[kb].update(sb, models.rate(kb));
      }
    } else {  // the top half's extra row when h is odd
      for (int x = 0; x < w; ++x) {
        const int ka = class_of(top_left, top_left2, top_up, top_up2, x);
        const int sa = decode_value(ka, models, top_rans, bits, &top_row[x], &valid);
        top_left2 = top_left;
        top_left = static_cast<uint32_t>(sa);
        top_cur[x] = static_cast<uint8_t>(sa);
        models.tokens[ka].update(sa, models.rate(ka));
      }
    }
  }
  *top_io = top_rans;
  if (h_bottom > 0) *bottom_io = bottom_rans;
  *bits_io = bits;
  return valid;
}

}  // namespace lw::codec
