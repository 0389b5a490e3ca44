#include "pipeline/store_verify.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "pipeline/reconstruct_bands.h"

namespace lw {
namespace {
// Thrown by the band callback to stop the reconstruction at a difference.
struct Stop {};
}  // namespace

SliceCheck check_slice(const StoreReader& store, int part, RowReader& rows, PixelType type,
                       bool stop_at_first_difference) {
  const PartHeader& h = store.header(part);
  const int W = h.original_width, C = static_cast<int>(h.channels.size());
  const bool integer = is_integer(type);
  const bool stop = stop_at_first_difference && integer;
  SliceCheck r;
  double diff2 = 0, want2 = 0;
  std::vector<float> row(static_cast<size_t>(W) * C);
  try {
    reconstruct_level_bands(store, part, 0, 0, [&](int y0, const Image& band) {
      for (int by = 0; by < band.height; ++by) {
        rows.next(row.data());
        for (int c = 0; c < C; ++c) {
          const float* back = band.plane(c) + static_cast<size_t>(by) * W;
          const float* in = row.data() + static_cast<size_t>(c) * W;
          for (int x = 0; x < W; ++x) {
            const double want = in[x];
            if (!std::isfinite(want)) continue;
            double got = back[x];
            if (integer) got = std::clamp(std::nearbyint(got), pixel_type_min(type), pixel_type_max(type));
            const double d = std::fabs(got - want);
            if (d > r.worst || (d > 0 && r.x < 0)) {
              r.worst = d;
              r.x = x, r.y = y0 + by, r.channel = c, r.got = got, r.want = want;
              if (stop) {
                r.stopped = true;
                throw Stop{};
              }
            }
            r.scale = std::max(r.scale, std::fabs(want));
            diff2 += (got - want) * (got - want);
            want2 += want * want;
          }
        }
      }
    });
  } catch (const Stop&) {
  }
  r.rel_l2 = want2 > 0 ? std::sqrt(diff2 / want2) : 0;
  return r;
}

}  // namespace lw
