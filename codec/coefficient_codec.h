// Lossless coding of tiles of wavelet coefficients: arrays in, bytes out.
// Pure compute: no files, no GL, no threads of its own (every function is
// safe to call from many threads at once).
//
// Integer tiles (the reversible integer transform). One blob per tile:
//   byte 0      mode:
//     0  zero       every value is 0; the blob is this one byte
//     1  direct     the values themselves, context-coded (detail bands)
//     2  MED        MED (LOCO-I) prediction residuals, context-coded
//                   (image-like tiles: the coarsest band)
//     3  stored     w*h int32, little-endian (incompressible tiles)
//     4  planar     residuals of a + b - c (left + up - up-left), context-coded
//                   (smooth ramps, which MED misses by a gradient)
//     5, 6, 7  row-lifted  the values after 1, 2, 3 levels of the reversible
//                   5/3 lifting along each row (JPEG 2000's, tile-local,
//                   symmetric extension at the tile's left and right edges,
//                   modulo 2^32), each row stored as [low | high | ...],
//                   context-coded (bands split only heightwise, whose rows
//                   are still smooth)
//   8 + modes 1, 2, 4-7 (9, 10, 12-15)  the same with half-octave tokens
//                   (the bit below a magnitude's top one in its token, in
//                   context, not raw; for tiles whose values are mostly
//                   below 129: detail bands). See plane_coder.h.
//   modes 1, 2, 4-7, 9, 10, 12-15: LEB128 varints a and (if w > 1) b, then a bytes of rANS
//   stream for the left columns [0, ceil(w/2)), b bytes for the others, then
//   the raw bit stream to the end of the blob. See plane_coder.cpp.
// A coded tile is never larger than 1 + 4*w*h bytes.
//
// Float tiles (the float transform of float input), bit-exact:
//   byte 0      16 (byte-shuffled zstd)
//   the rest    one zstd frame (content size and checksum set) of the 4*w*h
//               bytes: the first byte of every value, then the second, ...
//
// Decoders check everything they read: a blob that is truncated, has bytes
// appended, names an unknown mode, or whose streams do not end exactly where
// the coder left them throws CodecError. They never read outside the blob,
// never write outside the tile and always stop. (A flipped bit that still
// decodes consistently goes unnoticed in integer tiles, which carry no
// checksum; float tiles do, through zstd's.)
#pragma once
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace lw {

class CodecError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Tiles are 1..kMaxTileSide values on each side; larger throws CodecError.
constexpr int kMaxTileSide = 4096;

// Appends the coded form of a w x h tile of int32 coefficients (row stride
// `stride` >= w, in values) to *out.
void encode_int_tile(const int32_t* v, int w, int h, std::ptrdiff_t stride, std::vector<uint8_t>* out);

// Decodes exactly w*h values into out (row stride >= w). Throws CodecError
// (a short reason) on any corrupt, truncated or inconsistent input. On a
// throw, the tile in `out` holds unspecified values.
void decode_int_tile(const uint8_t* data, size_t size, int w, int h, int32_t* out, std::ptrdiff_t stride);

// Decodes only the first `rows` rows (1..h) of the w x h tile into out:
// exactly what decode_int_tile() gives there, for about rows/h of its
// work (the streams run row by row; the halves of a row do not, so there
// is no such cut by columns). For the tiles a window covers only the top
// of. Rows at and below `rows` are not written. Throws CodecError on what
// it reads that is corrupt; damage below those rows may go unnoticed.
void decode_int_tile_rows(const uint8_t* data, size_t size, int w, int h, int rows, int32_t* out,
                          std::ptrdiff_t stride);

// One tile for decode_int_tile_rows_pair(): decode_int_tile_rows()'s
// arguments, and the reason it is corrupt (empty if it decoded).
struct IntTileToDecode {
  const uint8_t* data;
  size_t size;
  int w, h, rows;
  int32_t* out;
  std::ptrdiff_t stride;
  std::string error;
};

// Decodes two tiles exactly as decode_int_tile_rows() does each, but both
// at once on this thread where they are coded planes of the same width:
// one tile's dependency chains leave the core idle much of the time, and
// two tiles' interleave. Never throws CodecError: a corrupt tile's reason
// goes to its `error` (what decode_int_tile_rows() would throw), and the
// other tile still decodes.
void decode_int_tile_rows_pair(IntTileToDecode* a, IntTileToDecode* b);

// Float32 tiles: lossless, bit-exact (NaN payloads, -0.0, denormals too).
void encode_float_tile(const float* v, int w, int h, std::ptrdiff_t stride, std::vector<uint8_t>* out);
void decode_float_tile(const uint8_t* data, size_t size, int w, int h, float* out, std::ptrdiff_t stride);

}  // namespace lw
