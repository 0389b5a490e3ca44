// Integer tiles: the blob framing, the choice of mode, MED prediction.
// The context model itself is in plane_coder.cpp.
#include "codec/coefficient_codec.h"

#include <algorithm>
#include <cstring>
#include <string>

#include "codec/bit_io.h"
#include "codec/plane_coder.h"
#include "codec/rans.h"
#include "codec/tile_checks.h"

namespace lw {
namespace {

using codec::BitReader;
using codec::BitWriter;
using codec::RansDecoder;
using codec::RansEncoder;

enum IntMode : uint8_t {
  kZero = 0,
  kDirect = 1,
  kMed = 2,
  kStored = 3,
  kPlanar = 4,
  kRowLifted = 5,  // 1 level; 6 and 7: 2 and 3 levels
  kRowLifted2 = 6,
  kRowLifted3 = 7,
  // Modes 1, 2, 4-7 plus kFineTokens: the same with half-octave tokens.
  kFineTokens = 8,
};

// The token set a coded mode's plane uses.
inline codec::TokenSet token_set_of(uint8_t mode) {
  return mode & kFineTokens ? codec::TokenSet::kHalfOctaves : codec::TokenSet::kOctaves;
}

// Row-lifted tiles (modes 5, 6, 7): 1, 2 or 3 levels of the 5/3 lifting
// along each row (see lift_row()). Measured on the balanced store of
// 2560x1600 photographs: 1 level alone saves 1.7-4.5%, the best of 1-3 per
// tile 1.8-5.5%.
constexpr int kMaxRowLevels = 3;

// Per-thread buffers, so that coding a tile allocates nothing once warm.
struct Scratch {
  RansEncoder left_rans, right_rans;
  std::vector<uint8_t> left_bytes, right_bytes;
  std::vector<uint8_t> raw_bits;
  std::vector<int32_t> residuals, planar;
  std::vector<int32_t> lifted, lift_tmp;
  std::vector<uint8_t> lifted_blob;
  std::vector<uint8_t> padded;       // decoding: the streams, each followed by zeros
  std::vector<uint8_t> padded_pair;  // the second tile's, decoding two at once
};
Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

inline uint32_t to_u32(int32_t v) { return static_cast<uint32_t>(v); }
inline int32_t to_i32(uint32_t u) { return static_cast<int32_t>(u); }  // modulo 2^32 (C++20 rule; GCC, Clang)

// Predictors for smooth tiles, from the left (a), upper (b) and upper-left
// (c) neighbours; the first row predicts from the left, the first column
// from above. MED is LOCO-I's median edge detector (good on image-like
// bands); planar, a + b - c, is exact on ramps, where MED is off by a
// gradient everywhere.
enum class Predictor { kMed, kPlanar };

template <Predictor P>
inline int32_t prediction(const int32_t* p, std::ptrdiff_t stride, int x, int y) {
  if (y == 0) return x == 0 ? 0 : p[-1];
  if (x == 0) return p[-stride];
  const int32_t a = p[-1], b = p[-stride], c = p[-stride - 1];
  if (P == Predictor::kMed) {
    if (c >= std::max(a, b)) return std::min(a, b);
    if (c <= std::min(a, b)) return std::max(a, b);
  }
  return to_i32(to_u32(a) + to_u32(b) - to_u32(c));  // modulo 2^32 (only the planar case can wrap)
}

// Residuals modulo 2^32, so that every int32 tile round-trips.
template <Predictor P>
void residuals(const int32_t* v, int w, int h, std::ptrdiff_t stride, int32_t* r) {
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int32_t* p = v + y * stride + x;
      r[static_cast<size_t>(y) * w + x] = to_i32(to_u32(*p) - to_u32(prediction<P>(p, stride, x, y)));
    }
}

template <Predictor P>
void reconstruct(int32_t* v, int w, int h, std::ptrdiff_t stride) {
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int32_t* p = v + y * stride + x;
      *p = to_i32(to_u32(*p) + to_u32(prediction<P>(p, stride, x, y)));
    }
}

// Row lifting (modes 5-7): the reversible integer 5/3 step of JPEG 2000 along
// each row, tile-locally (symmetric extension at the tile's own edges),
//   d = o - floor((e0 + e1) / 2),  c = e + floor((d0 + d1 + 2) / 4),
// lows to the front (ceil(n/2)), highs behind them, repeated on the lows
// for 1 to kMaxRowLevels levels; each row is then coded as [low | high],
// which the plane coder's two halves (lows rightwards, highs leftwards)
// keep apart. For tiles whose rows are still smooth (a band split only
// heightwise). The steps add and subtract modulo 2^32 a function of int32
// values computed in int64, so every int32 row round-trips and nothing
// overflows; extreme tiles simply code badly and lose the choice.

// floor(a / 2), floor(a / 4): arithmetic shifts (C++20's rule; GCC, Clang).
inline int64_t floor_half(int64_t a) { return a >> 1; }
inline int64_t floor_quarter(int64_t a) { return a >> 2; }
inline int32_t add_mod(int32_t a, int64_t b) { return to_i32(to_u32(a) + static_cast<uint32_t>(static_cast<uint64_t>(b))); }
inline int32_t sub_mod(int32_t a, int64_t b) { return to_i32(to_u32(a) - static_cast<uint32_t>(static_cast<uint64_t>(b))); }

// floor((a + b) / 2) and floor((a + b + 2) / 4) of int32 values, exact
// (the int64 sums' results) in int32 arithmetic, which vectorises: a = 2p
// + r, b = 2q + s gives p + q + floor((r + s) / 2), and likewise by 4.
inline int32_t floor_half_sum(int32_t a, int32_t b) { return (a >> 1) + (b >> 1) + (a & b & 1); }
inline int32_t floor_quarter_sum(int32_t a, int32_t b) { return (a >> 2) + (b >> 2) + (((a & 3) + (b & 3) + 2) >> 2); }

// One step on x[0..n) (n >= 2), through tmp (n values): the edges peeled
// off the loops, so that they vectorise.
void lift_row(int32_t* __restrict x, int n, int32_t* __restrict tmp) {
  const int nl = (n + 1) / 2, nh = n / 2;
  int32_t* __restrict lo = tmp;
  int32_t* __restrict hi = tmp + nl;
  for (int i = 0; i + 1 < nh; ++i) hi[i] = to_i32(to_u32(x[2 * i + 1]) - to_u32(floor_half_sum(x[2 * i], x[2 * i + 2])));
  {  // the last odd: e1 mirrored (x[2i]) where the row ends after it
    const int i = nh - 1;
    const int32_t e1 = 2 * i + 2 < n ? x[2 * i + 2] : x[2 * i];
    hi[i] = to_i32(to_u32(x[2 * i + 1]) - to_u32(floor_half_sum(x[2 * i], e1)));
  }
  lo[0] = to_i32(to_u32(x[0]) + to_u32(floor_quarter_sum(hi[0], hi[0])));
  for (int i = 1; i < nh; ++i) lo[i] = to_i32(to_u32(x[2 * i]) + to_u32(floor_quarter_sum(hi[i - 1], hi[i])));
  if (nl > nh) lo[nh] = to_i32(to_u32(x[2 * nh]) + to_u32(floor_quarter_sum(hi[nh - 1], hi[nh - 1])));
  std::copy_n(tmp, n, x);
}

// Its inverse, with the edges peeled off the loops.
void unlift_row(int32_t* x, int n, int32_t* tmp) {
  const int nl = (n + 1) / 2, nh = n / 2;
  const int32_t* lo = x;
  const int32_t* hi = x + nl;
  // The evens, into tmp[0..nl): d0 = hi[i - 1], d1 = hi[i], mirrored at the ends.
  int32_t* even = tmp;
  int32_t* odd = tmp + nl;
  even[0] = sub_mod(lo[0], floor_quarter(int64_t{hi[0]} + hi[0] + 2));
  for (int i = 1; i < nh; ++i) even[i] = sub_mod(lo[i], floor_quarter(int64_t{hi[i - 1]} + hi[i] + 2));
  if (nl > nh) even[nl - 1] = sub_mod(lo[nl - 1], floor_quarter(int64_t{hi[nh - 1]} + hi[nh - 1] + 2));
  // The odds: e0 = even[i], e1 = even[i + 1] (mirrored: even[i] at the end).
  const int inner = nl > nh ? nh : nh - 1;
  for (int i = 0; i < inner; ++i) odd[i] = add_mod(hi[i], floor_half(int64_t{even[i]} + even[i + 1]));
  if (inner < nh) odd[nh - 1] = add_mod(hi[nh - 1], floor_half(int64_t{even[nh - 1]} + even[nh - 1]));
  for (int i = 0; i < nh; ++i) {
    x[2 * i] = even[i];
    x[2 * i + 1] = odd[i];
  }
  if (nl > nh) x[n - 1] = even[nl - 1];
}

// The lengths of the successive lows a row of w values is lifted on, for
// `levels` steps (fewer if the row runs out); returns how many.
int row_lengths(int w, int levels, int* lengths) {
  int k = 0;
  for (int n = w; k < levels && n >= 2; n = (n + 1) / 2) lengths[k++] = n;
  return k;
}

// Lifts every row of the w x h tile r (stride w, already lifted `done`
// steps) once more, on its current lows.
void lift_rows_once(int32_t* r, int w, int h, int done, std::vector<int32_t>& tmp) {
  int lengths[8];
  if (row_lengths(w, done + 1, lengths) <= done) return;
  tmp.resize(static_cast<size_t>(w));
  for (int y = 0; y < h; ++y) lift_row(r + static_cast<size_t>(y) * w, lengths[done], tmp.data());
}

void unlift_rows(int32_t* v, int w, int h, std::ptrdiff_t stride, int levels, std::vector<int32_t>& tmp) {
  tmp.resize(static_cast<size_t>(w));
  int lengths[8];
  const int k = row_lengths(w, levels, lengths);
  for (int y = 0; y < h; ++y)
    for (int l = k - 1; l >= 0; --l) unlift_row(v + y * stride, lengths[l], tmp.data());
}

// A quick stand-in for the coded size: the bits of every magnitude. The
// bit length of |x| is the exponent field of double(x) less 1022 (x != 0;
// 0 for 0): exact for every int32, INT32_MIN included, and a loop the
// compiler vectorises. (The clz-and-test form was a fifth of a build's CPU:
// scalar, with two data-dependent branches per value, whose outcomes are
// coin flips in detail bands.)
uint64_t magnitude_bits(const int32_t* v, int w, int h, std::ptrdiff_t stride) {
  uint64_t exponents = 0, nonzero = 0;
  for (int y = 0; y < h; ++y) {
    const int32_t* row = v + y * stride;
    for (int x = 0; x < w; ++x) {
      const double d = row[x];
      uint64_t b;
      std::memcpy(&b, &d, sizeof b);
      exponents += (b >> 52) & 0x7ff;
      nonzero += row[x] != 0;
    }
  }
  return exponents - 1022 * nonzero;
}

void put_varint(uint32_t n, std::vector<uint8_t>* out) {
  while (n >= 0x80) {
    out->push_back(static_cast<uint8_t>(n | 0x80));
    n >>= 7;
  }
  out->push_back(static_cast<uint8_t>(n));
}

// Reads a varint of at most 5 bytes (< 2^32, no needless trailing bytes).
uint32_t get_varint(const uint8_t** p, const uint8_t* end) {
  uint32_t n = 0;
  for (int shift = 0; shift < 35; shift += 7) {
    if (*p == end) throw CodecError("truncated length");
    const uint8_t b = *(*p)++;
    if (shift == 28 && b > 0x0f) throw CodecError("bad length");
    n |= uint32_t{b & 0x7fu} << shift;
    if (!(b & 0x80)) {
      if (b == 0 && shift > 0) throw CodecError("bad length");
      return n;
    }
  }
  throw CodecError("bad length");
}

void store_raw(const int32_t* v, int w, int h, std::ptrdiff_t stride, std::vector<uint8_t>* out) {
  out->push_back(kStored);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const uint32_t u = to_u32(v[y * stride + x]);
      for (int b = 0; b < 4; ++b) out->push_back(static_cast<uint8_t>(u >> (8 * b)));
    }
}

// Appends a blob of modes 1, 2, 4-7 (or those + kFineTokens, where the
// half-octave tokens suit v): the mode, the stream sizes, the streams of the
// coded plane v.
void append_coded(Scratch& s, const int32_t* v, int w, int h, std::ptrdiff_t stride, IntMode mode,
                  std::vector<uint8_t>* out) {
  const codec::TokenSet set = codec::choose_token_set(v, w, h, stride);
  const size_t n = static_cast<size_t>(w) * h;
  s.left_rans.clear();
  s.right_rans.clear();
  s.raw_bits.clear();
  BitWriter bits(&s.raw_bits);
  bits.reserve(16 * n);  // typical; it grows if needed
  codec::encode_plane(v, w, h, stride, set, &s.left_rans, &s.right_rans, &bits);
  bits.flush();
  s.left_bytes.clear();
  s.right_bytes.clear();
  if (w > 1)
    RansEncoder::finish_pair(&s.left_rans, &s.left_bytes, &s.right_rans, &s.right_bytes);
  else
    s.left_rans.finish(&s.left_bytes);

  out->push_back(static_cast<uint8_t>(set == codec::TokenSet::kHalfOctaves ? mode | kFineTokens : mode));
  put_varint(static_cast<uint32_t>(s.left_bytes.size()), out);
  if (w > 1) put_varint(static_cast<uint32_t>(s.right_bytes.size()), out);
  out->insert(out->end(), s.left_bytes.begin(), s.left_bytes.end());
  out->insert(out->end(), s.right_bytes.begin(), s.right_bytes.end());
  out->insert(out->end(), s.raw_bits.begin(), s.raw_bits.end());
}

}  // namespace

void encode_int_tile(const int32_t* v, int w, int h, std::ptrdiff_t stride, std::vector<uint8_t>* out) {
  codec::check_tile_args("encode_int_tile", v, w, h, stride);
  const size_t blob_start = out->size();
  const size_t n = static_cast<size_t>(w) * h;

  const uint64_t direct_bits = magnitude_bits(v, w, h, stride);
  if (direct_bits == 0) {
    out->push_back(kZero);
    return;
  }
  // Detail bands (a few bits a value) are coded directly; image-like tiles
  // (the coarsest band) as residuals of whichever predictor looks cheaper.
  Scratch& s = scratch();
  IntMode mode = kDirect;
  uint64_t coded_bits = direct_bits;  // the estimate for the plane coded
  if (direct_bits > 3 * n) {
    s.residuals.resize(n);
    s.planar.resize(n);
    residuals<Predictor::kMed>(v, w, h, stride, s.residuals.data());
    residuals<Predictor::kPlanar>(v, w, h, stride, s.planar.data());
    const uint64_t med_bits = magnitude_bits(s.residuals.data(), w, h, w);
    const uint64_t planar_bits = magnitude_bits(s.planar.data(), w, h, w);
    if (std::min(med_bits, planar_bits) < direct_bits) mode = med_bits <= planar_bits ? kMed : kPlanar;
    coded_bits = std::min({direct_bits, med_bits, planar_bits});
    if (mode == kPlanar) s.residuals.swap(s.planar);
  }
  if (mode != kDirect)
    append_coded(s, s.residuals.data(), w, h, w, mode, out);
  else
    append_coded(s, v, w, h, stride, mode, out);
  // Row lifting (any tile not all zero), kept where smaller: coded at the
  // levels (1 and 2; 3 only where 2 won) whose magnitude bits are at most
  // those of the plane coded above. That cheap filter halves the encoder's
  // extra time on bands split both ways and costs nothing in size on the
  // balanced store (a 6% tighter one cost 0.1-0.2%).
  if (w >= 2) {
    s.lifted.resize(n);
    uint64_t lifted_bits[kMaxRowLevels + 1] = {};
    int levels_max = 0;
    for (int y = 0; y < h; ++y) std::copy_n(v + y * stride, w, s.lifted.begin() + static_cast<size_t>(y) * w);
    for (int levels = 1; levels <= kMaxRowLevels && (w >> (levels - 1)) >= 2; ++levels) {
      lift_rows_once(s.lifted.data(), w, h, levels - 1, s.lift_tmp);
      lifted_bits[levels] = magnitude_bits(s.lifted.data(), w, h, w);
      levels_max = levels;
    }
    bool any = false;
    for (int levels = 1; levels <= levels_max; ++levels) any |= lifted_bits[levels] <= coded_bits;
    if (any) {
      for (int y = 0; y < h; ++y) std::copy_n(v + y * stride, w, s.lifted.begin() + static_cast<size_t>(y) * w);
      for (int levels = 1; levels <= levels_max; ++levels) {
        lift_rows_once(s.lifted.data(), w, h, levels - 1, s.lift_tmp);
        if (lifted_bits[levels] > coded_bits) continue;
        s.lifted_blob.clear();
        append_coded(s, s.lifted.data(), w, h, w, static_cast<IntMode>(kRowLifted + levels - 1), &s.lifted_blob);
        if (s.lifted_blob.size() >= out->size() - blob_start) {
          if (levels >= 2) break;  // deeper rarely wins then
          continue;
        }
        out->resize(blob_start);
        out->insert(out->end(), s.lifted_blob.begin(), s.lifted_blob.end());
      }
    }
  }
  if (out->size() - blob_start > 1 + 4 * n) {  // e.g. full-range noise
    out->resize(blob_start);
    store_raw(v, w, h, stride, out);
  }
}

namespace {

bool is_coded_mode(uint8_t mode) {
  const int base = mode & ~kFineTokens;
  return mode < 16 && (base == kDirect || base == kMed || base == kPlanar || base >= kRowLifted);
}

// A blob of a coded mode, its streams copied into a padded buffer.
struct CodedStreams {
  uint8_t mode;
  RansDecoder left, right;
  BitReader bits;
};

// Parses the blob of a coded mode (is_coded_mode(data[0])) into streams in
// *buf, each followed by the zeros its decoder may read ahead.
CodedStreams open_coded(const uint8_t* data, size_t size, int w, std::vector<uint8_t>* buf) {
  const uint8_t* const end = data + size;
  const uint8_t* p = data + 1;
  const size_t left_size = get_varint(&p, end);
  const size_t right_size = w > 1 ? get_varint(&p, end) : 0;
  if (left_size > static_cast<size_t>(end - p) || right_size > static_cast<size_t>(end - p) - left_size)
    throw CodecError("truncated tile");
  // The decoders read ahead of their data unchecked (see rans.h, bit_io.h):
  // give each stream zeros behind it for what one row of values may read.
  const size_t bits_size = static_cast<size_t>(end - p) - left_size - right_size;
  const size_t rans_pad = codec::kRansReadAhead(w), bits_pad = codec::kBitReadAhead(codec::kMaxRowRawBits(w));
  buf->resize(left_size + right_size + bits_size + 2 * rans_pad + bits_pad);  // no need to clear it all
  uint8_t* const left_begin = buf->data();
  uint8_t* const right_begin = left_begin + left_size + rans_pad;
  uint8_t* const bits_begin = right_begin + right_size + rans_pad;
  std::memcpy(left_begin, p, left_size);
  std::memset(left_begin + left_size, 0, rans_pad);
  std::memcpy(right_begin, p + left_size, right_size);
  std::memset(right_begin + right_size, 0, rans_pad);
  std::memcpy(bits_begin, p + left_size + right_size, bits_size);
  std::memset(bits_begin + bits_size, 0, bits_pad);
  return {data[0], RansDecoder(left_begin, left_begin + left_size), RansDecoder(right_begin, right_begin + right_size),
          BitReader(bits_begin, bits_begin + bits_size)};
}

codec::PlaneToDecode plane_of(CodedStreams* s, int w, int h, int rows, int32_t* out, std::ptrdiff_t stride) {
  return {token_set_of(s->mode), &s->left, &s->right, &s->bits, w, h, rows, out, stride};
}

// After decode_plane(): the checks of where the streams ended, then the
// inverse of the mode's prediction or row lifting on the rows decoded.
void finish_coded(const CodedStreams& s, bool valid, int w, int h, int rows, int32_t* out, std::ptrdiff_t stride) {
  if (!valid) throw CodecError("invalid or truncated tile data");
  // The streams end where the last row leaves them; a part decode stops before.
  if (s.left.overrun() || (w > 1 && s.right.overrun()) || s.bits.overrun()) throw CodecError("truncated tile data");
  const bool whole = rows == h;
  if (whole && (!s.left.finished() || (w > 1 && !s.right.finished()))) throw CodecError("corrupt entropy stream");
  if (whole && !s.bits.finished()) throw CodecError("corrupt raw bits");
  // Each predictor and the row lifting reach only rows above and the row itself.
  const int base = s.mode & ~kFineTokens;
  if (base == kMed) reconstruct<Predictor::kMed>(out, w, rows, stride);
  if (base == kPlanar) reconstruct<Predictor::kPlanar>(out, w, rows, stride);
  if (base >= kRowLifted) unlift_rows(out, w, rows, stride, base - kRowLifted + 1, scratch().lift_tmp);
}

void check_rows(const IntTileToDecode& t) {
  codec::check_tile_args("decode_int_tile", t.out, t.w, t.h, t.stride);
  if (t.rows < 1 || t.rows > t.h) throw CodecError("rows outside the tile");
  if (t.data == nullptr || t.size == 0) throw CodecError("empty tile blob");
}

}  // namespace

void decode_int_tile(const uint8_t* data, size_t size, int w, int h, int32_t* out, std::ptrdiff_t stride) {
  decode_int_tile_rows(data, size, w, h, h, out, stride);
}

void decode_int_tile_rows(const uint8_t* data, size_t size, int w, int h, int rows, int32_t* out,
                          std::ptrdiff_t stride) {
  check_rows({data, size, w, h, rows, out, stride, {}});
  const uint8_t mode = data[0];
  const size_t n = static_cast<size_t>(w) * h;
  if (is_coded_mode(mode)) {
    CodedStreams s = open_coded(data, size, w, &scratch().padded);
    const codec::PlaneToDecode plane = plane_of(&s, w, h, rows, out, stride);
    const bool valid = codec::decode_plane(plane.set, plane.left, plane.right, plane.bits, w, h, rows, out, stride);
    finish_coded(s, valid, w, h, rows, out, stride);
    return;
  }
  switch (mode) {
    case kZero:
      if (size != 1) throw CodecError("zero tile with payload");
      for (int y = 0; y < rows; ++y) std::fill(out + y * stride, out + y * stride + w, 0);
      return;
    case kStored: {
      if (size != 1 + 4 * n) throw CodecError("stored tile of wrong size");
      const uint8_t* p = data + 1;
      for (int y = 0; y < rows; ++y)
        for (int x = 0; x < w; ++x, p += 4)
          out[y * stride + x] = to_i32(uint32_t{p[0]} | uint32_t{p[1]} << 8 | uint32_t{p[2]} << 16 |
                                       uint32_t{p[3]} << 24);
      return;
    }
    default:
      throw CodecError("unknown tile mode " + std::to_string(mode));
  }
}

void decode_int_tile_rows_pair(IntTileToDecode* a, IntTileToDecode* b) {
  a->error.clear();
  b->error.clear();
  const auto alone = [](IntTileToDecode* t) {
    try {
      decode_int_tile_rows(t->data, t->size, t->w, t->h, t->rows, t->out, t->stride);
    } catch (const CodecError& e) {
      t->error = e.what();
    }
  };
  bool paired = a->w == b->w && a->data != nullptr && a->size > 0 && b->data != nullptr && b->size > 0 &&
                is_coded_mode(a->data[0]) && is_coded_mode(b->data[0]);
  CodedStreams sa{}, sb{};
  if (paired) {
    try {
      check_rows(*a);
      check_rows(*b);
      sa = open_coded(a->data, a->size, a->w, &scratch().padded);
      sb = open_coded(b->data, b->size, b->w, &scratch().padded_pair);
    } catch (const CodecError&) {
      paired = false;  // each alone says which is wrong, and why
    }
  }
  if (!paired) {
    alone(a);
    alone(b);
    return;
  }
  bool valid[2];
  codec::decode_plane_pair(plane_of(&sa, a->w, a->h, a->rows, a->out, a->stride),
                           plane_of(&sb, b->w, b->h, b->rows, b->out, b->stride), valid);
  try {
    finish_coded(sa, valid[0], a->w, a->h, a->rows, a->out, a->stride);
  } catch (const CodecError& e) {
    a->error = e.what();
  }
  try {
    finish_coded(sb, valid[1], b->w, b->h, b->rows, b->out, b->stride);
  } catch (const CodecError& e) {
    b->error = e.what();
  }
}

}  // namespace lw
