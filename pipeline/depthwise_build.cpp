#include "pipeline/depthwise_build.h"

#include <atomic>
#include <chrono>
#include <mutex>

#include "common/io_error.h"
#include "pipeline/slice_build.h"
#include "pipeline/source_errors.h"
#include "store/store.h"
#include "wavelet/depthwise_lifting.h"
#include "wavelet/parallel.h"

namespace lw {

StoreBuildStats build_depthwise_store(const SliceSource& src, const std::string& out, const StoreBuildOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const SliceInfo& info = src.info();
  const int count = src.count();
  if (o.first_slice != 0 || (o.last_slice >= 0 && o.last_slice != count - 1))
    throw IoError(out, "--depthwise builds the whole stack (no --slices)");
  if (o.depthwise_levels < 1 || o.depthwise_levels > 16)
    throw IoError(out, "--depthwise wants 1..16 levels, got " + std::to_string(o.depthwise_levels));
  const ResolvedBuild r = resolve_build(src, out, o);
  if (o.depthwise_context < 0 || o.depthwise_context > r.levels)
    throw IoError(out, "--depthwise-context wants a level 0.." + std::to_string(r.levels) + ", got " +
                           std::to_string(o.depthwise_context));
  if (r.kind.transform != TransformKind::kInteger)
    throw IoError(out, "--depthwise needs the integer transform (8/16-bit input into a .lws store)");
  const std::string zname = o.depthwise_filter.empty() ? default_depthwise_filter_name() : o.depthwise_filter;
  const BalancedScheme& zscheme =
      with_source_wavelet_errors(out, [&]() -> const BalancedScheme& { return BalancedScheme::of(find_filter_set(zname)); });
  const std::vector<DepthGroup> groups = depth_groups(count, o.depthwise_levels, zscheme);
  if (groups.front().levels == 0)
    throw IoError(src.name(0), std::to_string(count) + " slices take no depthwise level of " + zname);

  std::vector<PartHeader> parts;
  for (int z = 0; z < count; ++z) {
    PartHeader h = r.header(src, z, o);
    h.depthwise_levels = o.depthwise_levels;
    h.depthwise_filter = zname;
    h.depthwise_context = o.depthwise_context;
    parts.push_back(h);
  }
  const std::unique_ptr<StoreWriter> writer = create_store(out, parts);
  const BalancedScheme& scheme = BalancedScheme::of(*r.filters);
  const int C = static_cast<int>(info.channels.size());
  const SliceShape shape{info.width, info.height, parts.front().padded_width, parts.front().padded_height, C, r.levels};
  const std::ptrdiff_t plane = static_cast<std::ptrdiff_t>(shape.padded_width) * shape.padded_height;

  const long long total = static_cast<long long>(info.width) * info.height * count;
  std::atomic<long long> done{0};
  std::mutex progress_mu;
  auto last = std::chrono::steady_clock::time_point{};
  const ProgressSink progress = [&](long long n) {
    const long long d = done += n;
    if (!o.progress) return;
    std::lock_guard<std::mutex> lock(progress_mu);
    const auto now = std::chrono::steady_clock::now();
    if (d < total && now - last < std::chrono::milliseconds(100)) return;
    last = now;
    o.progress(1, d, total);
  };

  // One group at a time, its slices built in parallel and its planes
  // transformed along z on every core: memory is one group.
  std::vector<int32_t> coef;  // [channel][slice of the group][plane]
  for (const DepthGroup& g : groups) {
    coef.assign(static_cast<size_t>(plane) * g.count * C, 0);
    const auto at = [&](int c, int z) { return coef.data() + (static_cast<size_t>(c) * g.count + z) * plane; };
    std::atomic<int> next{0};
    const int workers = std::max(1, std::min(o.build.threads <= 0 ? hardware_threads() : o.build.threads, g.count));
    parallel_for(workers, workers, [&](int, int) {
      for (int z; (z = next++) < g.count;) {
        auto rows = src.open(g.first + z);
        float lo = 0, hi = 0;
        build_integer_slice(*rows, scheme, shape, r.kind.color, [&](int c, int y, int x, int w, const int32_t* v) {
          std::copy_n(v, w, at(c, z) + static_cast<std::ptrdiff_t>(y) * shape.padded_width + x);
        }, progress, &lo, &hi);
        writer->set_value_range(g.first + z, lo, hi);
      }
    });
    // Along z: the whole planes, or each row of the level-D context.
    const int rw = shape.padded_width >> o.depthwise_context, rh = shape.padded_height >> o.depthwise_context;
    if (g.levels > 0)
      with_source_wavelet_errors(src.name(g.first), [&] {
        for (int c = 0; c < C; ++c) {
          if (o.depthwise_context == 0) {
            depth_decompose(at(c, 0), plane, plane, g.count, zscheme, g.levels, o.build.threads);
          } else {
            parallel_for(rh, o.build.threads, [&](int b, int e) {
              for (int y = b; y < e; ++y)
                depth_decompose(at(c, 0) + static_cast<std::ptrdiff_t>(y) * shape.padded_width, plane, rw, g.count,
                                zscheme, g.levels, 1);
            });
          }
        }
      });
    for (int z = 0; z < g.count; ++z)
      for (int c = 0; c < C; ++c)
        for (int y = 0; y < shape.padded_height; ++y)
          writer->put(g.first + z, c, y, 0, shape.padded_width, at(c, z) + static_cast<std::ptrdiff_t>(y) * shape.padded_width);
  }
  writer->commit();

  StoreBuildStats st;
  st.slices = count;
  st.levels = r.levels;
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  st.megapixels = static_cast<double>(info.width) * info.height * count / 1e6;
  return st;
}

}  // namespace lw
