// fuzz_codec: one integer tile blob through the decoders a store read uses,
// whole (decode_int_tile) and cut to its first rows (decode_int_tile_rows,
// what a window that covers only the top of a tile asks for). The first
// three bytes give the tile's width, height and the rows wanted; the rest is
// the blob. Besides the memory errors the sanitizers catch, the cut decode
// must give the very rows of a whole decode that succeeds, and never write
// at or below the rows it was asked for (nor outside the tile's columns).
#include <algorithm>
#include <cstdlib>
#include <vector>

#include "codec/coefficient_codec.h"
#include "tests/fuzz/fuzz_input.h"
#include "tests/fuzz/fuzz_targets.h"

namespace lw::fuzz {
namespace {

constexpr int32_t kUnwritten = 0x5a5a5a5a;
constexpr int kPad = 3;  // columns right of the tile in each row of the buffer

}  // namespace

int fuzz_codec(const uint8_t* data, size_t size) {
  if (size < 3) return 0;
  const int w = 1 + data[0] % 64, h = 1 + data[1] % 64, rows = 1 + data[2] % h;
  const uint8_t* blob = data + 3;
  const size_t blob_size = size - 3;
  const std::ptrdiff_t stride = w + kPad;
  std::vector<int32_t> whole(static_cast<size_t>(stride) * h, kUnwritten), top(whole.size(), kUnwritten);
  bool whole_ok = false;
  expect_refusal_or_success([&] {
    decode_int_tile(blob, blob_size, w, h, whole.data(), stride);
    whole_ok = true;
  });
  bool top_ok = false;
  expect_refusal_or_success([&] {
    decode_int_tile_rows(blob, blob_size, w, h, rows, top.data(), stride);
    top_ok = true;
  });
  // What the decoder promises (codec/coefficient_codec.h): a blob that
  // decodes whole decodes cut, to the same rows; damage below the cut may
  // go unnoticed, so a cut decode may succeed where the whole one throws.
  if (whole_ok && !top_ok) std::abort();
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < stride; ++x) {
      const size_t i = static_cast<size_t>(y) * stride + x;
      if (x >= w || y >= rows) {
        if (top[i] != kUnwritten) std::abort();  // written outside what was asked
      } else if (whole_ok && top[i] != whole[i]) {
        std::abort();  // not the whole decode's value
      }
    }
  return 0;
}

}  // namespace lw::fuzz
