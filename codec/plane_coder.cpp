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

#include "codec/plane_model.h"

namespace lw::codec {
namespace {

using namespace plane;  // NOLINT: the model's names, internal to codec/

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
//
// A row is decoded in two passes that read each stream in the order the
// encoder wrote it. First the tokens of both halves (and the escape symbol
// after each escaped token), which are the loop-carried chains (rANS state
// -> symbol -> next context -> its model -> next symbol) and nothing else.
// Then the raw bits, in step order (a, b, a, b, ...), which need only the
// tokens: a short loop with no chain but the bit position, four values a
// refill. The magnitudes the next row's contexts use come from the second
// pass, before that row starts. Each chain step is some 25 cycles of
// dependent latency, and a plane has two chains, so decode_plane_pair()
// runs two planes' four in one loop (1.1-1.2x on a loaded 2-core Zen 3;
// main's one-pass decoder measured the same as the two passes alone).

// Decodes one symbol of `model` from `rans` (the model is not adapted).
__attribute__((always_inline)) inline uint32_t decode_symbol(AdaptiveCdf& model, RansDecoder& rans) {
  const uint32_t e = model.find(rans.slot());
  uint32_t start, freq;
  model.interval(e, &start, &freq);
  rans.advance(start, freq);
  return e;
}

// Where a half-row's chain is: the last two tokens' neighbour magnitudes
// (L and LL) of each half (the right half's mirrored).
struct Chains {
  uint32_t la = 0, la2 = 0, lb = 0, lb2 = 0;
};

// Decodes one token of `model` from `rans`: its symbol in find_pc()'s form.
__attribute__((always_inline)) inline uint32_t decode_token(const AdaptiveCdf& model, RansDecoder& rans) {
  const uint32_t pc = model.find_pc(rans.slot());
  uint32_t start, freq;
  model.interval_pc(pc, &start, &freq);
  rans.advance(start, freq);
  return pc;
}

// The escape symbol after an escaped token, into escape[x].
__attribute__((always_inline)) inline void decode_escape_symbol(Models& models, RansDecoder& rans, uint8_t* escape,
                                                                int x) {
  const uint32_t e = decode_symbol(models.escape, rans);
  models.escape.update(e, kEscapeRate);
  escape[x] = static_cast<uint8_t>(e);
  models.row_escapes = true;
}

// The escape symbols of a step whose token pa or pb (or both) is the
// escape: a's, then b's. Rare, so out of the loop.
__attribute__((noinline, cold)) void decode_escape_symbols(Models& models, RansDecoder* left, RansDecoder* right,
                                                           uint32_t pa, uint32_t pb, uint8_t* escape, int xa, int xb) {
  if (pa == 0) decode_escape_symbol(models, *left, escape, xa);
  if (pb == 0) decode_escape_symbol(models, *right, escape, xb);
}

// Pass 1, one step: the tokens at xa (left half) and xb (right half) in
// find_pc()'s form (0: the escape), and the escape symbol after each
// escaped one. The models adapt as the encoder's did: both halves'
// searches, then both updates. (mb's class needs nothing of a's token, and
// a's decode changes no token model.)
__attribute__((always_inline)) inline void decode_token_step(Models& models, const uint32_t* above, int rate,
                                                             RansDecoder& left, RansDecoder& right, uint8_t* token,
                                                             uint8_t* escape, int xa, int xb, Chains& c) {
  AdaptiveCdf& ma = models.model(above[xa] + 2 * c.la + c.la2);
  AdaptiveCdf& mb = models.model(above[xb] + 2 * c.lb + c.lb2);
  const uint32_t pa = decode_token(ma, left);
  const uint32_t pb = decode_token(mb, right);
  token[xa] = static_cast<uint8_t>(pa);
  token[xb] = static_cast<uint8_t>(pb);
  if (__builtin_expect((pa == 0) | (pb == 0), 0)) {
    // Out of line, through copies, so that left and right never have their
    // address taken and the loop keeps them in registers.
    RansDecoder l = left, r = right;
    decode_escape_symbols(models, &l, &r, pa, pb, escape, xa, xb);
    left = l;
    right = r;
  }
  c.la2 = c.la;
  c.la = models.pc_token.neighbour[pa];
  c.lb2 = c.lb;
  c.lb = models.pc_token.neighbour[pb];
  ma.update_to(models.pc_targets.of_pc(pa), rate);
  mb.update_to(models.pc_targets.of_pc(pb), rate);
}

// Pass 1, the middle value of a row of odd width (in the left half, last).
__attribute__((always_inline)) inline void decode_token_middle(Models& models, const uint32_t* above, int rate,
                                                               RansDecoder& left, uint8_t* token, uint8_t* escape,
                                                               int xa, const Chains& c) {
  AdaptiveCdf& ma = models.model(above[xa] + 2 * c.la + c.la2);
  const uint32_t pa = decode_token(ma, left);
  token[xa] = static_cast<uint8_t>(pa);
  if (pa == 0) decode_escape_symbol(models, left, escape, xa);
  ma.update_to(models.pc_targets.of_pc(pa), rate);
}

// Pass 1 of a row: token[x] for every x (find_pc()'s form), escape[x]
// where token[x] is the escape.
__attribute__((always_inline)) inline void decode_row_tokens(Models& models, const uint32_t* above, int w, int rate,
                                                             RansDecoder& left, RansDecoder& right, uint8_t* token,
                                                             uint8_t* escape) {
  const int w_left = (w + 1) / 2, w_right = w - w_left;
  Chains c;
  for (int xa = 0, xb = w - 1; xa < w_right; ++xa, --xb)
    decode_token_step(models, above, rate, left, right, token, escape, xa, xb, c);
  if (w_left > w_right) decode_token_middle(models, above, rate, left, token, escape, w_left - 1, c);
}

// The raw bits of an escaped value whose escape symbol is e: the rest of
// its token (2 bits, or 5 for half-octaves, where e is the last symbol),
// then its low bits and sign (see encode_value(), encode_fine_escape()).
// Returns false for a token no magnitude has, having read what the
// one-pass decoder read.
bool decode_escape_bits(bool fine, uint32_t e, BitReader& bits, int32_t* value, uint32_t* magnitude) {
  if (fine) {  // m - 128 as its octave token - 1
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

// Pass 2, one value at x: its raw bits after token[x]. The caller has made
// sure (hold()) that the reader holds kMaxTokenRawBits bits. kMayEscape:
// whether token[x] may be the escape (false where the row has none).
template <bool kMayEscape>
__attribute__((always_inline)) inline void decode_value_bits(const Models& models, BitReader& bits,
                                                             const uint8_t* token, const uint8_t* escape, int x,
                                                             int32_t* row, uint16_t* cur, bool* valid) {
  const uint32_t pc = token[x];
  if (kMayEscape && __builtin_expect(pc == 0, 0)) {  // the escape
    BitReader b = bits;  // a copy, so that `bits` never has its address taken
    uint32_t m = 0;
    *valid &= decode_escape_bits(models.fine, escape[x], b, &row[x], &m);
    b.hold();  // what the caller made sure of, for the values after this one
    bits = b;
    cur[x] = capped(m);
    return;
  }
  // Branch-free: zero reads no bits and gives 0; the low bit read is the sign.
  const uint32_t b = bits.get_held(models.pc_token.raw_bits[pc]);
  const uint32_t m = models.pc_token.base[pc] + (b >> 1);
  const uint32_t negate = 0u - (b & 1);
  row[x] = static_cast<int32_t>((m ^ negate) - negate);
  cur[x] = static_cast<uint16_t>(m);  // below the cap
}

// Pass 2 of a row: the values and their magnitudes, in step order, two
// steps a refill (an escape refills after itself).
static_assert(4 * kMaxTokenRawBits <= 56, "hold() makes sure of 56 bits");
template <bool kMayEscape>
void decode_row_bits(const Models& models, BitReader& bits_io, const uint8_t* token, const uint8_t* escape, int w,
                     int32_t* row, uint16_t* cur, bool* valid) {
  const int w_left = (w + 1) / 2, w_right = w - w_left;
  BitReader bits = bits_io;  // a local, so that its state can stay in registers
  bool ok = true;
  int xa = 0, xb = w - 1;
  for (; xa + 1 < w_right; xa += 2, xb -= 2) {
    bits.hold();
    decode_value_bits<kMayEscape>(models, bits, token, escape, xa, row, cur, &ok);
    decode_value_bits<kMayEscape>(models, bits, token, escape, xb, row, cur, &ok);
    decode_value_bits<kMayEscape>(models, bits, token, escape, xa + 1, row, cur, &ok);
    decode_value_bits<kMayEscape>(models, bits, token, escape, xb - 1, row, cur, &ok);
  }
  if (xa < w_right) {
    bits.hold();
    decode_value_bits<kMayEscape>(models, bits, token, escape, xa, row, cur, &ok);
    decode_value_bits<kMayEscape>(models, bits, token, escape, xb, row, cur, &ok);
  }
  if (w_left > w_right) {
    bits.hold();
    decode_value_bits<kMayEscape>(models, bits, token, escape, w_left - 1, row, cur, &ok);
  }
  bits_io = bits;
  *valid &= ok;
}

// Pass 2 of a row after pass 1 (which noted whether the row has an escape).
inline void decode_row_bits(Models& models, BitReader& bits, const uint8_t* token, const uint8_t* escape, int w,
                            int32_t* row, uint16_t* cur, bool* valid) {
  if (models.row_escapes)
    decode_row_bits<true>(models, bits, token, escape, w, row, cur, valid);
  else
    decode_row_bits<false>(models, bits, token, escape, w, row, cur, valid);
  models.row_escapes = false;
}

// One row's tokens and escape symbols, per thread.
std::vector<uint8_t>& row_symbols() {
  thread_local std::vector<uint8_t> b;
  return b;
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

namespace {

// Rows [y, h) of one plane, alone: false where a stream ran out (the
// decoders then stay where they were). Not inlined, so that the pair
// decoder's rest (a taller plane) runs this loop as it is, not a copy the
// compiler thinks cold; the decoders are copied into locals, which stay in
// registers.
__attribute__((noinline)) bool decode_rows(Models& models, MagnitudeRows& rows, RansDecoder* left_io,
                                           RansDecoder* right_io, BitReader* bits_io, uint8_t* token, uint8_t* escape,
                                           int w, int y, int h, int32_t* out, std::ptrdiff_t stride, bool* valid) {
  RansDecoder left = *left_io, right = *right_io;
  BitReader bits = *bits_io;
  for (; y < h; ++y, rows.next_row()) {
    // The decoders read unchecked within a row (a row reads at most
    // kRansReadAhead(w) bytes of each rANS stream and kMaxRowRawBits(w) raw
    // bits), so check here that they are still inside their data.
    if (left.overrun() || right.overrun() || bits.overrun()) return false;
    rows.start_row();
    decode_row_tokens(models, rows.above(), w, adaptation_rate(y * w), left, right, token, escape);
    decode_row_bits(models, bits, token, escape, w, out + y * stride, rows.cur(), valid);
  }
  *left_io = left;
  *right_io = right;
  *bits_io = bits;
  return true;
}

}  // namespace

bool decode_plane(TokenSet set, RansDecoder* left_io, RansDecoder* right_io, BitReader* bits_io, int w, int h,
                  int rows_wanted, int32_t* out, std::ptrdiff_t stride) {
  h = std::min(h, rows_wanted);
  const int w_right = w / 2;
  // Plain locals throughout, so that the compiler keeps the loops' state in
  // registers (it cannot for objects behind pointers that `out` might alias).
  RansDecoder left = *left_io;
  RansDecoder right = w_right > 0 ? *right_io : *left_io;
  BitReader bits = *bits_io;
  Models models(set);
  MagnitudeRows rows(w);
  std::vector<uint8_t>& symbols = row_symbols();
  symbols.resize(2 * static_cast<size_t>(w));
  bool valid = true;
  if (!decode_rows(models, rows, &left, &right, &bits, symbols.data(), symbols.data() + w, w, 0, h, out, stride,
                   &valid))
    return false;
  *left_io = left;
  if (w_right > 0) *right_io = right;
  *bits_io = bits;
  return valid;
}

void decode_plane_pair(const PlaneToDecode& pa, const PlaneToDecode& pb, bool valid_out[2]) {
  const int w = pa.w, w_left = (w + 1) / 2, w_right = w - w_left;
  const int ha = std::min(pa.h, pa.rows), hb = std::min(pb.h, pb.rows);
  RansDecoder left_a = *pa.left, right_a = w_right > 0 ? *pa.right : *pa.left;
  RansDecoder left_b = *pb.left, right_b = w_right > 0 ? *pb.right : *pb.left;
  BitReader bits_a = *pa.bits, bits_b = *pb.bits;
  Models models_a(pa.set), models_b(pb.set);
  MagnitudeRows rows_a(w, 0), rows_b(w, 1);
  std::vector<uint8_t>& symbols = row_symbols();
  symbols.resize(4 * static_cast<size_t>(w));
  uint8_t* const token_a = symbols.data();
  uint8_t* const escape_a = token_a + w;
  uint8_t* const token_b = escape_a + w;
  uint8_t* const escape_b = token_b + w;
  bool valid_a = true, valid_b = true;
  int y = 0;
  // The rows both have, in lockstep: four chains (two halves of each) in
  // one loop, which the CPU overlaps.
  for (const int both = std::min(ha, hb); y < both; ++y, rows_a.next_row(), rows_b.next_row()) {
    if (left_a.overrun() || right_a.overrun() || bits_a.overrun()) break;
    if (left_b.overrun() || right_b.overrun() || bits_b.overrun()) break;
    rows_a.start_row();
    rows_b.start_row();
    const int rate = adaptation_rate(y * w);
    const uint32_t* const above_a = rows_a.above();
    const uint32_t* const above_b = rows_b.above();
    Chains ca, cb;
    for (int xa = 0, xb = w - 1; xa < w_right; ++xa, --xb) {
      decode_token_step(models_a, above_a, rate, left_a, right_a, token_a, escape_a, xa, xb, ca);
      decode_token_step(models_b, above_b, rate, left_b, right_b, token_b, escape_b, xa, xb, cb);
    }
    if (w_left > w_right) {
      decode_token_middle(models_a, above_a, rate, left_a, token_a, escape_a, w_left - 1, ca);
      decode_token_middle(models_b, above_b, rate, left_b, token_b, escape_b, w_left - 1, cb);
    }
    decode_row_bits(models_a, bits_a, token_a, escape_a, w, pa.out + y * pa.stride, rows_a.cur(), &valid_a);
    decode_row_bits(models_b, bits_b, token_b, escape_b, w, pb.out + y * pb.stride, rows_b.cur(), &valid_b);
  }
  // The rest of each alone (a taller plane, or the other of one that ran
  // out), from the streams written back: the loop's own decoders never
  // have their address taken, so that they stay in registers.
  const auto rest = [&](const PlaneToDecode& p, RansDecoder left, RansDecoder right, BitReader bits,
                        Models& models, MagnitudeRows& rows, uint8_t* token, uint8_t* escape, int h, bool valid) {
    RansDecoder right_copy = right;  // for w == 1, where p.right is not used
    *p.left = left;
    *p.bits = bits;
    RansDecoder* const right_io = w_right > 0 ? p.right : &right_copy;
    if (w_right > 0) *p.right = right;
    return decode_rows(models, rows, p.left, right_io, p.bits, token, escape, w, y, h, p.out, p.stride, &valid) &&
           valid;
  };
  valid_out[0] = rest(pa, left_a, right_a, bits_a, models_a, rows_a, token_a, escape_a, ha, valid_a);
  valid_out[1] = rest(pb, left_b, right_b, bits_b, models_b, rows_b, token_b, escape_b, hb, valid_b);
}

}  // namespace lw::codec
