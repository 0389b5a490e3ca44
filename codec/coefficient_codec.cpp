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

enum IntMode : uint8_t { kZero = 0, kDirect = 1, kMed = 2, kStored = 3, kPlanar = 4 };

// Per-thread buffers, so that coding a tile allocates nothing once warm.
struct Scratch {
  RansEncoder left_rans, right_rans;
  std::vector<uint8_t> left_bytes, right_bytes;
  std::vector<uint8_t> raw_bits;
  std::vector<int32_t> residuals, planar;
  std::vector<uint8_t> padded;  // decoding: the streams, each followed by zeros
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

inline int bit_length(uint32_t x) { return x == 0 ? 0 : 32 - __builtin_clz(x); }
inline uint32_t magnitude(int32_t v) { return v < 0 ? 0u - to_u32(v) : to_u32(v); }

// A quick stand-in for the coded size: the bits of every magnitude.
uint64_t magnitude_bits(const int32_t* v, int w, int h, std::ptrdiff_t stride) {
  uint64_t bits = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) bits += bit_length(magnitude(v[y * stride + x]));
  return bits;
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
  if (direct_bits > 3 * n) {
    s.residuals.resize(n);
    s.planar.resize(n);
    residuals<Predictor::kMed>(v, w, h, stride, s.residuals.data());
    residuals<Predictor::kPlanar>(v, w, h, stride, s.planar.data());
    const uint64_t med_bits = magnitude_bits(s.residuals.data(), w, h, w);
    const uint64_t planar_bits = magnitude_bits(s.planar.data(), w, h, w);
    if (std::min(med_bits, planar_bits) < direct_bits) mode = med_bits <= planar_bits ? kMed : kPlanar;
    if (mode == kPlanar) s.residuals.swap(s.planar);
  }
  const bool predict = mode != kDirect;

  s.left_rans.clear();
  s.right_rans.clear();
  s.raw_bits.clear();
  BitWriter bits(&s.raw_bits);
  bits.reserve(16 * n);  // typical; it grows if needed
  if (predict)
    codec::encode_plane(s.residuals.data(), w, h, w, &s.left_rans, &s.right_rans, &bits);
  else
    codec::encode_plane(v, w, h, stride, &s.left_rans, &s.right_rans, &bits);
  bits.flush();
  s.left_bytes.clear();
  s.right_bytes.clear();
  if (w > 1)
    RansEncoder::finish_pair(&s.left_rans, &s.left_bytes, &s.right_rans, &s.right_bytes);
  else
    s.left_rans.finish(&s.left_bytes);

  out->push_back(mode);
  put_varint(static_cast<uint32_t>(s.left_bytes.size()), out);
  if (w > 1) put_varint(static_cast<uint32_t>(s.right_bytes.size()), out);
  out->insert(out->end(), s.left_bytes.begin(), s.left_bytes.end());
  out->insert(out->end(), s.right_bytes.begin(), s.right_bytes.end());
  out->insert(out->end(), s.raw_bits.begin(), s.raw_bits.end());
  if (out->size() - blob_start > 1 + 4 * n) {  // e.g. full-range noise
    out->resize(blob_start);
    store_raw(v, w, h, stride, out);
  }
}

void decode_int_tile(const uint8_t* data, size_t size, int w, int h, int32_t* out, std::ptrdiff_t stride) {
  codec::check_tile_args("decode_int_tile", out, w, h, stride);
  if (data == nullptr || size == 0) throw CodecError("empty tile blob");
  const uint8_t* const end = data + size;
  const uint8_t mode = data[0];
  const size_t n = static_cast<size_t>(w) * h;
  switch (mode) {
    case kZero:
      if (size != 1) throw CodecError("zero tile with payload");
      for (int y = 0; y < h; ++y) std::fill(out + y * stride, out + y * stride + w, 0);
      return;
    case kStored: {
      if (size != 1 + 4 * n) throw CodecError("stored tile of wrong size");
      const uint8_t* p = data + 1;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x, p += 4)
          out[y * stride + x] = to_i32(uint32_t{p[0]} | uint32_t{p[1]} << 8 | uint32_t{p[2]} << 16 |
                                       uint32_t{p[3]} << 24);
      return;
    }
    case kDirect:
    case kMed:
    case kPlanar: {
      const uint8_t* p = data + 1;
      const size_t left_size = get_varint(&p, end);
      const size_t right_size = w > 1 ? get_varint(&p, end) : 0;
      if (left_size > static_cast<size_t>(end - p) || right_size > static_cast<size_t>(end - p) - left_size)
        throw CodecError("truncated tile");
      // The decoders read ahead of their data unchecked (see rans.h, bit_io.h):
      // give each stream zeros behind it for what one row of values may read.
      const size_t bits_size = static_cast<size_t>(end - p) - left_size - right_size;
      const size_t rans_pad = codec::kRansReadAhead(w), bits_pad = codec::kBitReadAhead(codec::kMaxRowRawBits(w));
      std::vector<uint8_t>& buf = scratch().padded;
      buf.resize(left_size + right_size + bits_size + 2 * rans_pad + bits_pad);  // no need to clear it all
      uint8_t* const left_begin = buf.data();
      uint8_t* const right_begin = left_begin + left_size + rans_pad;
      uint8_t* const bits_begin = right_begin + right_size + rans_pad;
      std::memcpy(left_begin, p, left_size);
      std::memset(left_begin + left_size, 0, rans_pad);
      std::memcpy(right_begin, p + left_size, right_size);
      std::memset(right_begin + right_size, 0, rans_pad);
      std::memcpy(bits_begin, p + left_size + right_size, bits_size);
      std::memset(bits_begin + bits_size, 0, bits_pad);
      RansDecoder left(left_begin, left_begin + left_size);
      RansDecoder right(right_begin, right_begin + right_size);
      BitReader bits(bits_begin, bits_begin + bits_size);
      const bool valid = codec::decode_plane(&left, &right, &bits, w, h, out, stride);
      if (!valid) throw CodecError("invalid or truncated tile data");
      if (!left.finished() || (w > 1 && !right.finished())) throw CodecError("corrupt entropy stream");
      if (!bits.finished()) throw CodecError("corrupt raw bits");
      if (mode == kMed) reconstruct<Predictor::kMed>(out, w, h, stride);
      if (mode == kPlanar) reconstruct<Predictor::kPlanar>(out, w, h, stride);
      return;
    }
    default:
      throw CodecError("unknown tile mode " + std::to_string(mode));
  }
}

}  // namespace lw
