#include "pipeline/roi_keep_bands.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <type_traits>

#include "pipeline/reconstruct.h"
#include "pipeline/source_errors.h"
#include "wavelet/band_norm_rows.h"
#include "wavelet/color_transform.h"
#include "wavelet/compression.h"
#include "wavelet/kth_largest.h"

namespace lw {
namespace {

BandNorms norms_of(const PartHeader& h) {
  const BalancedScheme& scheme = BalancedScheme::of(h.filter);
  const double gains[2] = {h.detail_gain[0], h.detail_gain[1]};
  return h.transform == TransformKind::kInteger ? BandNorms(scheme, h.padded_width, h.padded_height, h.levels, gains)
                                                : BandNorms(scheme, h.padded_width, h.padded_height, h.levels);
}

bool fits(const PartHeader& h, const RoiRequest& req) {
  return h.layout == Layout::kBalanced && req.level >= 0 && req.level <= h.levels && req.levels_up >= 0 &&
         req.levels_up <= req.level && req.width > 0 && req.height > 0 && req.x >= 0 && req.y >= 0 &&
         req.x <= (h.padded_width >> req.level) - req.width && req.y <= (h.padded_height >> req.level) - req.height;
}

// Every channel's selection at once, one pass over the footprint per round:
// T and Source as the part's transform reads (window_threshold's values).
template <class T, class Source>
std::vector<double> thresholds(const StoreReader& store, int part, const std::vector<Rect>& footprint, double keep,
                               size_t collect_limit) {
  const PartHeader& h = store.header(part);
  const BandNorms norms = norms_of(h);
  const BandNormRows<double> weights(norms, h.padded_width, h.padded_height, h.levels);
  const int C = static_cast<int>(h.channels.size());
  long long count = 0;
  for (const Rect& r : footprint) count += static_cast<long long>(r.width) * r.height;
  // keep_fraction_threshold's rank: the ceil(fraction x count)-th largest.
  const long long k = static_cast<long long>(std::ceil(keep * static_cast<double>(static_cast<size_t>(count))));
  std::vector<KthLargest> select;
  for (int c = 0; c < C; ++c) select.emplace_back(count, std::clamp(k, 1LL, count), collect_limit ? collect_limit : size_t{1} << 22);
  std::vector<int> channels(C);
  std::iota(channels.begin(), channels.end(), 0);
  std::vector<T> buf;
  const auto all_done = [&] {
    return std::all_of(select.begin(), select.end(), [](const KthLargest& s) { return s.done(); });
  };
  while (!all_done()) {
    for (KthLargest& s : select)
      if (!s.done()) s.begin_pass();
    for (const Rect& r : footprint) {
      const int rows = std::max(1, (1 << 20) / std::max(1, r.width));
      for (int y0 = r.y; y0 < r.y + r.height; y0 += rows) {
        const Rect chunk{r.x, y0, r.width, std::min(rows, r.y + r.height - y0)};
        store.prefetch(part, channels, {chunk});
        buf.resize(static_cast<size_t>(chunk.width) * chunk.height);
        for (int c = 0; c < C; ++c) {
          if (select[c].done()) continue;
          Source(store, part, c).read(chunk, buf.data(), chunk.width);
          for (int y = 0; y < chunk.height; ++y) {
            const double* w = weights.row(chunk.y + y) + chunk.x;
            const T* v = buf.data() + static_cast<size_t>(y) * chunk.width;
            for (int x = 0; x < chunk.width; ++x)
              select[c].add(std::isinf(w[x]) ? w[x] : std::fabs(static_cast<double>(v[x])) * w[x]);
          }
        }
      }
    }
    for (KthLargest& s : select)
      if (!s.done()) s.end_pass();
  }
  std::vector<double> out;
  for (const KthLargest& s : select) out.push_back(s.value());
  return out;
}

// The bands, through one query-window reconstructor of the part's type:
// int32_t for integer parts (exact, then the colour transform undone, as
// reconstruct_roi's integer windows), float otherwise.
template <class T, class Source>
void keep_bands(const StoreReader& store, int part, const RoiRequest& req, const std::vector<double>& tau,
                int band_rows, const BandSink& sink) {
  const PartHeader& h = store.header(part);
  const BandNorms norms = norms_of(h);
  RoiReconstructor<T> roi(BalancedScheme::of(h.filter), h.padded_width, h.padded_height, h.levels);
  const int C = static_cast<int>(h.channels.size());
  std::vector<Source> all;
  all.reserve(C);
  for (int c = 0; c < C; ++c) all.emplace_back(store, part, c);
  std::vector<ThresholdedSource<T>> some;
  some.reserve(C);
  for (int c = 0; c < C; ++c) some.emplace_back(all[c], norms, tau[c]);
  std::vector<int> channels(C);
  std::iota(channels.begin(), channels.end(), 0);
  Image band;
  band.channel_names = h.channels;
  band.pixel_type = PixelType::kFloat;
  band.width = req.width << req.levels_up;
  std::vector<T> out;
  for (int y = 0; y < req.height; y += band_rows) {
    RoiRequest sub = req;
    sub.y = req.y + y;
    sub.height = std::min(band_rows, req.height - y);
    band.height = sub.height << req.levels_up;
    const size_t n = static_cast<size_t>(band.width) * band.height;
    out.resize(n * C);
    store.prefetch(part, channels, roi.footprint(sub, false));
    for (int c = 0; c < C; ++c)
      roi.reconstruct(some[c], sub, PlaneView<T>{out.data() + c * n, band.width, band.width, band.height});
    if constexpr (std::is_same_v<T, int32_t>) {
      if (h.color != ColorTransform::kNone) inverse_color(h.color, out.data(), out.data() + n, out.data() + 2 * n, n);
    }
    band.planes.assign(out.begin(), out.end());
    sink(y << req.levels_up, band);
  }
}

}  // namespace

std::vector<double> roi_keep_thresholds(const StoreReader& store, int part, const RoiRequest& req, double keep,
                                        size_t collect_limit) {
  const PartHeader& h = store.header(part);
  return with_source(store.name(), [&] {
    if (!(keep > 0 && keep <= 1)) throw std::invalid_argument("the fraction of coefficients to keep must be in (0, 1]");
    RoiReconstructor<float> geometry(BalancedScheme::of(h.filter), h.padded_width, h.padded_height, h.levels);
    geometry.check(req);
    const std::vector<Rect> footprint = geometry.footprint(req, false);
    return h.transform == TransformKind::kInteger
               ? thresholds<int32_t, IntegerStoreSource>(store, part, footprint, keep, collect_limit)
               : thresholds<float, StoreSource>(store, part, footprint, keep, collect_limit);
  });
}

void reconstruct_roi_keep_bands(const StoreReader& store, int part, const RoiRequest& req, double keep, int band_rows,
                                const BandSink& sink, size_t collect_limit) {
  if (keep == 1) return reconstruct_roi_bands(store, part, req, band_rows, sink);
  const PartHeader& h = store.header(part);
  if (!fits(h, req) || !(keep > 0 && keep < 1)) return sink(0, reconstruct_roi(store, part, req, keep));
  if (band_rows <= 0) {  // about 2 MiB of float samples a band, as reconstruct_roi_bands
    const double row_bytes = static_cast<double>(static_cast<long long>(req.width) << req.levels_up) *
                             h.channels.size() * sizeof(float) * (1 << req.levels_up);
    band_rows = std::max(1, static_cast<int>((2u << 20) / row_bytes));
  }
  const std::vector<double> tau = roi_keep_thresholds(store, part, req, keep, collect_limit);
  with_source(store.name(), [&] {
    if (h.transform == TransformKind::kInteger)
      keep_bands<int32_t, IntegerStoreSource>(store, part, req, tau, band_rows, sink);
    else
      keep_bands<float, StoreSource>(store, part, req, tau, band_rows, sink);
    return 0;
  });
}

}  // namespace lw
