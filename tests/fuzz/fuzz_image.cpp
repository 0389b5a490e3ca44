// fuzz_image: one input file through the build's input path (open_slices,
// every row of every slice) and through read_image.
#include <algorithm>
#include <cstring>
#include <vector>

#include "io/image_io.h"
#include "io/slice_source.h"
#include "tests/fuzz/fuzz_input.h"
#include "tests/fuzz/fuzz_targets.h"

namespace lw::fuzz {
namespace {

// The file name's extension from the content, so a seed stays a real file
// and a mutation keeps its format as long as it keeps the magic.
const char* extension_of(const uint8_t* d, size_t n) {
  const auto starts = [&](const char* m, size_t k) { return n >= k && std::memcmp(d, m, k) == 0; };
  if (starts("\x89PNG", 4)) return "png";
  if (starts("II*\0", 4) || starts("MM\0*", 4)) return "tif";
  if (starts("\x76\x2f\x31\x01", 4)) return "exr";
  if (starts("P5", 2) || starts("P6", 2)) return "pnm";
  if (starts("\x5c\x01\0\0", 4) || starts("\0\0\x01\x5c", 4) || starts("\x1c\x02\0\0", 4)) return "nii";  // NIfTI-1/2 sizeof_hdr
  if (starts("\x1f\x8b", 2)) return "nii.gz";
  return "tif";
}

// Samples per slice the harness reads (see fuzz_store.cpp).
constexpr long long kMaxSamples = 1 << 18;

}  // namespace

int fuzz_image(const uint8_t* data, size_t size) {
  const std::string path = write_input(data, size, extension_of(data, size));
  expect_refusal_or_success([&] {
    const std::unique_ptr<SliceSource> src = open_slices({path});
    const SliceInfo& info = src->info();
    const long long channels = static_cast<long long>(info.channels.size());
    if (static_cast<long long>(info.width) * info.height * std::max(1LL, channels) > kMaxSamples) return;
    std::vector<float> row(static_cast<size_t>(std::max(0, info.width)) * channels);
    for (int s = 0; s < std::min(src->count(), 4); ++s) {
      (void)src->name(s);
      auto rows = src->open(s);
      for (int y = 0; y < info.height; ++y) rows->next(row.data());
    }
    if (src->count() > 0 && channels > 0) read_slice_channel(*src, 0, static_cast<int>(channels - 1));
    read_image(path);
  });
  return 0;
}

}  // namespace lw::fuzz
