// fuzz_store: a store of either format, from a memory byte source through
// open_store, as info, reconstruct and roi read it.
#include <algorithm>

#include "store/store.h"
#include "pipeline/reconstruct.h"
#include "pipeline/transform_build.h"
#include "tests/fuzz/fuzz_input.h"
#include "tests/fuzz/fuzz_targets.h"

namespace lw::fuzz {
namespace {

// Sizes the harness reconstructs: the fuzzer looks for memory errors and
// wrong refusals, not for slow big images (a valid header may declare any
// size). Negative or zero sizes still go through: the reader must refuse them.
constexpr long long kMaxSamples = 1 << 18;

bool affordable(const PartHeader& h) {
  const long long channels = static_cast<long long>(std::max<size_t>(1, h.channels.size()));
  return static_cast<long long>(h.padded_width) * h.padded_height * channels <= kMaxSamples &&
         static_cast<long long>(h.original_width) * h.original_height * channels <= kMaxSamples;
}

}  // namespace

int fuzz_store(const uint8_t* data, size_t size) {
  // From memory: the reader takes any byte source, as a remote store would be.
  const auto source = std::make_shared<MemoryByteSource>(data, size, "fuzz-input");
  expect_refusal_or_success([&] {
    const auto store = open_store(source, 4u << 20);
    for (int p = 0; p < std::min(store->parts(), 4); ++p) {
      const PartHeader& h = store->header(p);
      if (part_of_slice(*store, h.slice) < 0) continue;
      if (!affordable(h)) continue;
      // info's text; then the coarse image, the full image and one window.
      (void)pixel_type_name(h.pixel_type), (void)layout_name(h.layout), (void)fit_name(h.fit);
      (void)transform_kind_name(h.transform), (void)color_transform_name(h.color), (void)store_codec_name(h.codec);
      reconstruct_level(*store, p, h.levels);
      reconstruct_level(*store, p, 0);
      if (h.levels >= 1 && h.layout == Layout::kBalanced) {
        RoiRequest r;
        r.level = h.levels;
        r.levels_up = 1;
        r.width = r.height = std::max(1, std::min(8, std::min(h.padded_width, h.padded_height) >> h.levels));
        reconstruct_roi(*store, p, r, 0.5);
      }
    }
  });
  return 0;
}

}  // namespace lw::fuzz
