#include "pipeline/reconstruct_bands.h"

#include <algorithm>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "common/io_error.h"
#include "io/image_backend.h"
#include "pipeline/reconstruct.h"
#include "pipeline/source_errors.h"
#include "wavelet/color_transform.h"
#include "wavelet/error.h"
#include "wavelet/layout_rows.h"
#include "wavelet/parallel.h"
#include "wavelet/roi.h"
#include "wavelet/scratch.h"

namespace lw {
namespace {

// A resampled build's level 0 is the transform's level 0 resized back to
// the original size (pipeline/reconstruct.cpp): by bands of the resize.
bool resampled_level(const PartHeader& h, int level) { return h.fit == Fit::kResample && level == 0; }

// Rows of a level, every layout: query windows as wide as the level for
// the balanced one (wavelet/roi.h), the layouts' own band reconstructor for
// the others (wavelet/layout_rows.h), which only float parts use.
template <class T>
class LevelRows {
 public:
  LevelRows(const PartHeader& h, int level) : level_(level) {
    const BalancedScheme& scheme = BalancedScheme::of(h.filter);
    if (h.layout == Layout::kBalanced) {
      balanced_.emplace(scheme, h.padded_width, h.padded_height, h.levels);
    } else if constexpr (std::is_floating_point_v<T>) {
      other_.emplace(scheme, h.layout, h.padded_width, h.padded_height, h.levels);
    } else {
      throw WaveletError("reconstruct", std::string("an integer transform in the ") + layout_name(h.layout) + " layout");
    }
  }
  // The transform rectangles rows [y0, y0 + rows), first `width` columns, read.
  std::vector<Rect> footprint(int y0, int rows, int width) const {
    if (balanced_) return balanced_->footprint(request(y0, rows, width), false);
    if constexpr (std::is_floating_point_v<T>) return other_->footprint(level_, y0, rows, width);
    return {};
  }
  void reconstruct(const CoefficientSource<T>& src, int y0, PlaneView<T> out) {
    if (balanced_) return balanced_->reconstruct(src, request(y0, out.height, out.width), out);
    if constexpr (std::is_floating_point_v<T>) other_->reconstruct(src, level_, y0, out);
  }

 private:
  RoiRequest request(int y0, int rows, int width) const { return RoiRequest{level_, 0, y0, width, rows, 0}; }
  int level_;
  std::optional<RoiReconstructor<T>> balanced_;
  std::optional<LayoutRowReconstructor<std::conditional_t<std::is_floating_point_v<T>, T, float>>> other_;
};

// The rectangles cut by columns into parts of about shares[i] of each
// one's width (shares summing to 1), at tile boundaries, so that no tile
// falls in two parts of one rectangle.
std::vector<std::vector<Rect>> column_parts(const std::vector<Rect>& rects, int tile, const std::vector<double>& shares) {
  std::vector<std::vector<Rect>> parts(shares.size());
  for (const Rect& r : rects) {
    int x0 = r.x;
    double at = 0;
    for (size_t i = 0; i < shares.size(); ++i) {
      at += shares[i];
      int x1 = i + 1 == shares.size() ? r.x + r.width : r.x + static_cast<int>(r.width * at);
      x1 = std::clamp((x1 + tile / 2) / tile * tile, x0, r.x + r.width);
      if (i + 1 == shares.size()) x1 = r.x + r.width;
      if (x1 > x0) parts[i].push_back({x0, r.y, x1 - x0, r.height});
      x0 = x1;
    }
  }
  return parts;
}

// Band after band through one band reconstructor: T = int32_t for
// integer-transform parts (exact, then the colour transform undone), float
// otherwise. Mirrors pipeline/reconstruct.cpp's windows and
// wavelet/layouts.cpp's steps, so that the samples are the very ones the
// whole level gives.
template <class T, class Source>
void stream_bands(const StoreReader& store, int part, int level, int band_rows, const BandSink& sink) {
  const PartHeader& h = store.header(part);
  LevelRows<T> roi(h, level);
  const LevelExtent size = original_extent(h, level);
  const int C = static_cast<int>(h.channels.size());
  std::vector<int> channels(C);
  for (int c = 0; c < C; ++c) channels[c] = c;
  std::vector<Source> sources;
  for (int c = 0; c < C; ++c) sources.emplace_back(store, part, c);
  Image band;
  band.channel_names = h.channels;
  band.pixel_type = h.pixel_type;
  band.width = size.width;
  std::vector<int32_t> ints;  // integer parts: the band before the colour transform
  struct Band {
    int y0, height;
  };
  const auto band_at = [&](int y0) { return Band{y0, std::min(band_rows, size.height - y0)}; };
  const auto footprint = [&](const Band& b) { return roi.footprint(b.y0, b.height, size.width); };
  const auto transform = [&](const Band& req) {
    const size_t n = static_cast<size_t>(band.width) * band.height;
    if constexpr (std::is_same_v<T, int32_t>) {
      ints.resize(n * C);
      for (int c = 0; c < C; ++c)
        roi.reconstruct(sources[c], req.y0, PlaneView<int32_t>{ints.data() + c * n, band.width, band.width, band.height});
      if (h.color != ColorTransform::kNone) inverse_color(h.color, ints.data(), ints.data() + n, ints.data() + 2 * n, n);
      std::copy(ints.begin(), ints.begin() + static_cast<std::ptrdiff_t>(n * C), band.planes.begin());
    } else {
      for (int c = 0; c < C; ++c)
        roi.reconstruct(sources[c], req.y0, PlaneView<float>{band.plane(c), band.width, band.width, band.height});
    }
  };
  // The next band's tiles are decoded while this band is transformed (the
  // transform runs on one thread; alone, it left the other cores idle): the
  // other threads start on their columns of its footprint at once, this one
  // transforms, then decodes the columns left to it. The transform is the
  // smaller part of a band's work, so on 2 cores this thread takes 40% of
  // the columns and both finish about together; on more, none.
  const int threads = hardware_threads();
  std::vector<double> shares(threads, 1.0 / std::max(1, threads - 1));
  if (threads == 2) shares = {0.4, 0.6};
  else if (threads > 2) shares[0] = 0;
  if (size.height > 0) store.prefetch(part, channels, footprint(band_at(0)));
  for (int y0 = 0; y0 < size.height; y0 += band_rows) {
    const Band req = band_at(y0);
    band.height = req.height;
    band.planes.resize(static_cast<size_t>(band.width) * band.height * C);
    if (threads > 1 && y0 + band_rows < size.height) {
      const std::vector<std::vector<Rect>> parts =
          column_parts(footprint(band_at(y0 + band_rows)), h.tile_size, shares);
      parallel_for(threads, threads, [&](int t, int) {
        if (t == 0) transform(req);
        store.prefetch(part, channels, parts[t]);
      });
    } else {
      transform(req);
    }
    sink(y0, band);
  }
}

// A resampled build's level 0, by bands: each band of output rows resized
// from the transform's level-0 rows it reads alone (the resize has a
// support of a few rows, io/image_backend.h), so the very samples of the
// whole level resized. Those rows overlap the next band's by the resize's
// support (a few rows, reconstructed again).
void resample_bands(const StoreReader& store, int part, int band_rows, const BandSink& sink) {
  const PartHeader& h = store.header(part);
  const ImageBackend& resizer = image_backend();
  LevelRows<float> rows(h, 0);
  const int W = h.padded_width, H = h.padded_height, ow = h.original_width, oh = h.original_height;
  const int C = static_cast<int>(h.channels.size());
  std::vector<int> channels(C);
  for (int c = 0; c < C; ++c) channels[c] = c;
  Image band;
  band.channel_names = h.channels;
  band.pixel_type = h.pixel_type;
  band.width = ow;
  UninitializedVector<float> level0;  // one channel's transform rows
  for (int y0 = 0; y0 < oh; y0 += band_rows) {
    const int y1 = std::min(oh, y0 + band_rows);
    int sy0 = 0, sy1 = 0;
    resizer.resize_source_rows(W, H, ow, oh, y0, y1, &sy0, &sy1);
    store.prefetch(part, channels, rows.footprint(sy0, sy1 - sy0, W));
    band.height = y1 - y0;
    band.planes.resize(static_cast<size_t>(ow) * band.height * C);
    level0.resize(static_cast<size_t>(W) * (sy1 - sy0));
    for (int c = 0; c < C; ++c) {
      rows.reconstruct(StoreSource(store, part, c), sy0, PlaneView<float>{level0.data(), W, W, sy1 - sy0});
      resizer.resize_rows(level0.data(), W, H, sy0, sy1, ow, oh, y0, y1, band.plane(c));
    }
    sink(y0, band);
  }
}

}  // namespace

LevelExtent reconstructed_extent(const PartHeader& h, int level) {
  if (h.fit == Fit::kResample && level == 0) return {h.original_width, h.original_height};
  return original_extent(h, level);
}

int default_band_rows(const PartHeader& h, int level, size_t band_bytes) {
  const LevelExtent size = reconstructed_extent(h, level);
  const double row_bytes = static_cast<double>(std::max(1, size.width)) * h.channels.size() * sizeof(float);
  const int tile = std::max(1, h.tile_size);
  const int rows = static_cast<int>(static_cast<double>(band_bytes) / row_bytes) / tile * tile;
  return std::max(tile, rows);
}

size_t band_cache_bytes(const PartHeader& h, int level, int band_rows) {
  // A band's footprint in the transform is about its own rows of samples,
  // full width, plus the tiles its margins and tile rounding reach at each
  // level (about three tile rows in all); twice that keeps what the next
  // band shares (the last tile row of each level's details, the coarse
  // levels) through the cache's LRU shards (measured: 1x decodes the level's
  // tiles 2.9 times, 2x 1.05 times). The standard layout's details are as
  // wide as the level at every level, so each coarser level keeps a whole
  // tile row in use for several bands: one more tile row a level. A
  // resampled level 0 reads the transform's rows (its width) and the
  // resize's support.
  const LevelExtent size = reconstructed_extent(h, level);
  const int tile = std::max(1, h.tile_size);
  double rows = 2 * (band_rows + 3.0 * tile);
  if (h.layout == Layout::kStandard)  // the coarser levels' margins are in their tile rows
    rows = 2 * (band_rows + static_cast<double>(tile)) + static_cast<double>(h.levels - level + 2) * tile;
  double width = size.width;
  if (resampled_level(h, level)) {
    rows = rows * h.padded_height / std::max(1, h.original_height) + 32;
    width = std::max(width, static_cast<double>(h.padded_width));
  }
  const double bytes = rows * (width + tile) * h.channels.size() * sizeof(float);
  return std::max<size_t>(4u << 20, static_cast<size_t>(bytes));
}

double whole_level_bytes(const PartHeader& h, int level) {
  return 24 * static_cast<double>(h.padded_width >> level) * (h.padded_height >> level) * h.channels.size();
}

double band_reconstruction_bytes(const PartHeader& h, int level, int band_rows) {
  if (band_rows <= 0) band_rows = default_band_rows(h, level);
  const double C = static_cast<double>(h.channels.size());
  const LevelExtent size = reconstructed_extent(h, level);
  // int32 and float copies of every channel, the reconstructor's four or
  // five buffers of one channel (with margins), a writer's conversion; a
  // resampled level 0 also holds one channel's transform rows.
  const double band = static_cast<double>(size.width) * band_rows * sizeof(float);
  double bytes = (3 * C + 5) * band + static_cast<double>(band_cache_bytes(h, level, band_rows));
  if (resampled_level(h, level))
    bytes += static_cast<double>(h.padded_width) * (band_rows * h.padded_height / std::max(1, h.original_height) + 16) *
             sizeof(float);
  return bytes;
}

std::string out_of_memory_reason(const PartHeader& h, int level, int band_rows) {
  const auto mib = [](double b) { return std::to_string(static_cast<long long>(b / (1 << 20)) + 1); };
  const LevelExtent size = reconstructed_extent(h, level);
  std::string why = "out of memory: level " + std::to_string(level) + " (" + std::to_string(size.width) + "x" +
                    std::to_string(size.height) + ") needs about " + mib(band_reconstruction_bytes(h, level, band_rows)) +
                    " MiB, in bands of " + std::to_string(band_rows > 0 ? band_rows : default_band_rows(h, level)) +
                    " full-width rows";
  if (level < h.levels)
    why += "; use --level " + std::to_string(level + 1) + " (about " + mib(band_reconstruction_bytes(h, level + 1, 0)) +
           " MiB) or a window ('lenswave roi')";
  return why;
}

void reconstruct_level_bands(const StoreReader& store, int part, int level, int band_rows, const BandSink& sink) {
  const PartHeader& h = store.header(part);
  if (level < 0 || level > h.levels)
    throw IoError(store.name(), "level " + std::to_string(level) + " is outside 0.." + std::to_string(h.levels));
  if (band_rows <= 0) band_rows = default_band_rows(h, level);
  with_source(store.name(), [&] {
    if (resampled_level(h, level))
      resample_bands(store, part, band_rows, sink);
    else if (h.transform == TransformKind::kInteger)
      stream_bands<int32_t, IntegerStoreSource>(store, part, level, band_rows, sink);
    else
      stream_bands<float, StoreSource>(store, part, level, band_rows, sink);
    return 0;
  });
}

void reconstruct_roi_bands(const StoreReader& store, int part, const RoiRequest& req, int band_rows,
                           const BandSink& sink) {
  if (band_rows <= 0) {
    const double row_bytes = static_cast<double>(static_cast<long long>(req.width) << req.levels_up) *
                             store.header(part).channels.size() * sizeof(float) * (1 << req.levels_up);
    band_rows = std::max(1, static_cast<int>((2u << 20) / row_bytes));
  }
  const PartHeader& h = store.header(part);
  const bool inside = req.level >= 0 && req.level <= h.levels && req.levels_up >= 0 && req.levels_up <= req.level &&
                      req.width > 0 && req.height > 0 && req.x >= 0 && req.y >= 0 &&
                      req.x <= (h.padded_width >> req.level) - req.width &&
                      req.y <= (h.padded_height >> req.level) - req.height;
  // The whole window: its own error for a request outside the store.
  if (!inside || band_rows >= req.height) return sink(0, reconstruct_roi(store, part, req, 1));
  // Each band's tiles whole first: a window alone decodes only the top of
  // the tiles it covers only the top of, and the next band would decode
  // those again for the rest.
  const RoiReconstructor<float> plan(BalancedScheme::of(h.filter), h.padded_width, h.padded_height, h.levels);
  std::vector<int> channels(h.channels.size());
  for (size_t c = 0; c < channels.size(); ++c) channels[c] = static_cast<int>(c);
  for (int y = 0; y < req.height; y += band_rows) {
    RoiRequest sub = req;
    sub.y = req.y + y;
    sub.height = std::min(band_rows, req.height - y);
    if (h.layout == Layout::kBalanced) store.prefetch(part, channels, plan.footprint(sub, false));
    sink(y << req.levels_up, reconstruct_roi(store, part, sub, 1));
  }
}

}  // namespace lw
