// Float tiles: the four bytes of each value split into four planes (sign and
// exponent bytes are alike across a tile, mantissa bytes are noise), then
// zstd. Bit-exact because only bytes move.
#include <zstd.h>

#include <cstring>
#include <memory>

#include "codec/coefficient_codec.h"
#include "codec/tile_checks.h"

namespace lw {
namespace {

constexpr uint8_t kShuffledZstd = 16;
// Low levels already find what there is in shuffled planes; higher ones
// cost encode time for little.
constexpr int kZstdLevel = 3;

struct ZstdContexts {
  std::unique_ptr<ZSTD_CCtx, size_t (*)(ZSTD_CCtx*)> c{ZSTD_createCCtx(), ZSTD_freeCCtx};
  std::unique_ptr<ZSTD_DCtx, size_t (*)(ZSTD_DCtx*)> d{ZSTD_createDCtx(), ZSTD_freeDCtx};
  std::vector<uint8_t> planes;
};
ZstdContexts& contexts() {
  thread_local ZstdContexts z;
  return z;
}

inline uint32_t float_bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}
inline float bits_float(uint32_t u) {
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

}  // namespace

void encode_float_tile(const float* v, int w, int h, std::ptrdiff_t stride, std::vector<uint8_t>* out) {
  codec::check_tile_args("encode_float_tile", v, w, h, stride);
  ZstdContexts& z = contexts();
  const size_t n = static_cast<size_t>(w) * h;
  z.planes.resize(4 * n);
  size_t i = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x, ++i) {
      const uint32_t u = float_bits(v[y * stride + x]);
      for (int b = 0; b < 4; ++b) z.planes[b * n + i] = static_cast<uint8_t>(u >> (8 * b));
    }
  const size_t start = out->size();
  out->resize(start + 1 + ZSTD_compressBound(4 * n));
  (*out)[start] = kShuffledZstd;
  ZSTD_CCtx_reset(z.c.get(), ZSTD_reset_session_and_parameters);
  ZSTD_CCtx_setParameter(z.c.get(), ZSTD_c_compressionLevel, kZstdLevel);
  ZSTD_CCtx_setParameter(z.c.get(), ZSTD_c_checksumFlag, 1);
  ZSTD_CCtx_setParameter(z.c.get(), ZSTD_c_contentSizeFlag, 1);
  const size_t coded = ZSTD_compress2(z.c.get(), out->data() + start + 1, out->size() - start - 1, z.planes.data(), 4 * n);
  if (ZSTD_isError(coded)) {
    out->resize(start);
    throw CodecError(std::string("zstd: ") + ZSTD_getErrorName(coded));
  }
  out->resize(start + 1 + coded);
}

void decode_float_tile(const uint8_t* data, size_t size, int w, int h, float* out, std::ptrdiff_t stride) {
  codec::check_tile_args("decode_float_tile", out, w, h, stride);
  if (data == nullptr || size == 0) throw CodecError("empty tile blob");
  if (data[0] != kShuffledZstd) throw CodecError("not a float tile");
  const size_t n = static_cast<size_t>(w) * h;
  const uint8_t* frame = data + 1;
  const size_t frame_size = size - 1;
  // Exactly one frame, of exactly this tile's bytes: no junk after it.
  if (ZSTD_getFrameContentSize(frame, frame_size) != 4 * n) throw CodecError("float tile of wrong size");
  if (ZSTD_findFrameCompressedSize(frame, frame_size) != frame_size) throw CodecError("corrupt float tile");
  ZstdContexts& z = contexts();
  z.planes.resize(4 * n);
  const size_t got = ZSTD_decompressDCtx(z.d.get(), z.planes.data(), 4 * n, frame, frame_size);
  if (ZSTD_isError(got) || got != 4 * n) throw CodecError("corrupt float tile");
  size_t i = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x, ++i) {
      uint32_t u = 0;
      for (int b = 0; b < 4; ++b) u |= uint32_t{z.planes[b * n + i]} << (8 * b);
      out[y * stride + x] = bits_float(u);
    }
}

}  // namespace lw
