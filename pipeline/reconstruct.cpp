#include "pipeline/reconstruct.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>

#include "common/io_error.h"
#include "io/image_backend.h"
#include "pipeline/source_errors.h"
#include "wavelet/color_transform.h"
#include "wavelet/compression.h"
#include "wavelet/error.h"
#include "wavelet/layouts.h"
#include "wavelet/padding.h"
#include "wavelet/parallel.h"

namespace lw {

Image reconstruct_level(const TransformData& t, int level, int threads, const std::string& source) {
  return with_source(source, [&] {
    const TransformHeader& h = t.header;
    const BalancedScheme& s = BalancedScheme::of(h.filter);
    const Layout layout = h.layout;
    if (level < 0 || level > h.levels)
      throw WaveletError("reconstruct", "level " + std::to_string(level) + " is outside 0.." + std::to_string(h.levels));
    const int W = h.padded_width, H = h.padded_height;
    Image img;
    img.channel_names = h.channels;
    img.pixel_type = h.pixel_type;
    // Crop to the samples that cover the original image at this level; a
    // resampled build's level 0 is resized back to the original size.
    const LevelExtent crop_to = original_extent(h, level);
    const bool back_to_original = h.fit == Fit::kResample && level == 0;
    img.width = back_to_original ? h.original_width : crop_to.width;
    img.height = back_to_original ? h.original_height : crop_to.height;
    img.planes.resize(static_cast<size_t>(img.width) * img.height * h.channels.size());
    std::vector<float> work(static_cast<size_t>(W) * H);
    BalancedTransform2D<float> engine(s, {threads});
    for (int c = 0; c < img.channels(); ++c) {
      std::copy(t.plane(c), t.plane(c) + work.size(), work.begin());
      PlaneView<float> p{work.data(), W, W, H};
      if (layout == Layout::kBalanced) engine.reconstruct(p, h.levels, level);
      else reconstruct(p, s, h.levels, level, layout, {threads});
      if (back_to_original) {
        const std::vector<float> r = image_backend().resize(work.data(), W, H, img.width, img.height);
        std::copy(r.begin(), r.end(), img.plane(c));
      } else {
        crop(PlaneView<const float>{work.data(), W, W, H}, PlaneView<float>{img.plane(c), img.width, img.width, img.height});
      }
    }
    return img;
  });
}

namespace {
// One reconstructor per thread and transform geometry, reused: its buffers
// are then warm (fresh pages cost more than the arithmetic on these machines).
template <class T>
RoiReconstructor<T>& reconstructor(const BalancedScheme& scheme, int width, int height, int levels) {
  thread_local std::unique_ptr<RoiReconstructor<T>> cached;
  thread_local const BalancedScheme* key_scheme = nullptr;
  thread_local int key[3] = {-1, -1, -1};
  if (!cached || key_scheme != &scheme || key[0] != width || key[1] != height || key[2] != levels) {
    cached = std::make_unique<RoiReconstructor<T>>(scheme, width, height, levels);
    key_scheme = &scheme;
    key[0] = width, key[1] = height, key[2] = levels;
  }
  return *cached;
}

// Every window is reconstructed here, channel by channel: `source_of(c)`
// gives channel c's coefficients, `context_of(c)` (when set) its whole
// padded level-d image to start from. Values in the input's units.
Image reconstruct_window(const PartHeader& h, const RoiRequest& req, const std::string& path,
                         const std::function<std::unique_ptr<CoefficientSource<float>>(int)>& source_of,
                         const std::function<const float*(int)>& context_of = nullptr, double keep = 1) {
  return with_source(path, [&] {
    if (!(keep > 0 && keep <= 1)) throw std::invalid_argument("the fraction of coefficients to keep must be in (0, 1]");
    const BalancedScheme& scheme = BalancedScheme::of(h.filter);
    RoiReconstructor<float>& roi = reconstructor<float>(scheme, h.padded_width, h.padded_height, h.levels);
    roi.check(req);
    std::unique_ptr<BandNorms> norms;
    if (keep < 1) norms = std::make_unique<BandNorms>(scheme, h.padded_width, h.padded_height, h.levels);
    const int cw = h.padded_width >> req.level, ch = h.padded_height >> req.level;
    Image img;
    img.channel_names = h.channels;
    img.pixel_type = h.pixel_type;
    img.width = req.width << req.levels_up;
    img.height = req.height << req.levels_up;
    img.planes.resize(static_cast<size_t>(img.width) * img.height * h.channels.size());
    for (int c = 0; c < img.channels(); ++c) {
      const auto all = source_of(c);
      std::optional<ThresholdedSource<float>> some;  // each channel keeps its own largest coefficients
      if (norms) some.emplace(*all, *norms, window_threshold(*all, roi.footprint(req, context_of != nullptr), *norms, keep));
      const CoefficientSource<float>& src = some ? static_cast<const CoefficientSource<float>&>(*some) : *all;
      const PlaneView<float> out{img.plane(c), img.width, img.width, img.height};
      if (context_of) roi.reconstruct(src, req, PlaneView<const float>{context_of(c), cw, cw, ch}, out);
      else roi.reconstruct(src, req, out);
    }
    return img;
  });
}

std::function<std::unique_ptr<CoefficientSource<float>>(int)> store_channels(const StoreReader& store, int part) {
  return [&store, part](int c) { return std::make_unique<StoreSource>(store, part, c); };
}

// A window of an integer-transform part: every channel through the integer
// engine (exact), the colour transform undone, then float in the input's
// units. A `context` (the whole padded level-d image, as reconstructed here)
// goes back to the transform's domain first: the colour transform is exactly
// invertible on integers, so that gives the very samples the window needs.
Image reconstruct_window_integer(const StoreReader& store, int part, const RoiRequest& req, const Image* context,
                                 double keep) {
  const PartHeader& h = store.header(part);
  return with_source(store.name(), [&] {
    if (!(keep > 0 && keep <= 1)) throw std::invalid_argument("the fraction of coefficients to keep must be in (0, 1]");
    const BalancedScheme& scheme = BalancedScheme::of(h.filter);
    RoiReconstructor<int32_t>& roi = reconstructor<int32_t>(scheme, h.padded_width, h.padded_height, h.levels);
    roi.check(req);
    const int C = static_cast<int>(h.channels.size());
    const int cw = h.padded_width >> req.level, ch = h.padded_height >> req.level;
    const size_t csize = static_cast<size_t>(cw) * ch;
    // Only the context samples the window reads are converted (grow-only
    // buffer: the rest is never looked at).
    thread_local std::vector<int32_t> ctx;
    if (context) {
      if (context->width != cw || context->height != ch || context->channels() != C)
        throw WaveletError("roi", "internal: context image is not the whole padded level " + std::to_string(req.level));
      if (ctx.size() < csize * C) ctx.resize(csize * C);
      const Rect r = roi.context_rect(req);
      thread_local std::vector<int32_t> row;
      row.resize(static_cast<size_t>(r.width) * C);
      for (int y = r.y; y < r.y + r.height; ++y) {
        for (int c = 0; c < C; ++c)
          for (int x = 0; x < r.width; ++x)
            row[static_cast<size_t>(c) * r.width + x] =
                static_cast<int32_t>(std::lrint(context->plane(c)[static_cast<size_t>(y) * cw + r.x + x]));
        if (h.color != ColorTransform::kNone)
          forward_color(h.color, row.data(), row.data() + r.width, row.data() + 2 * static_cast<size_t>(r.width), r.width);
        for (int c = 0; c < C; ++c)
          std::copy_n(row.data() + static_cast<size_t>(c) * r.width, r.width,
                      ctx.data() + c * csize + static_cast<size_t>(y) * cw + r.x);
      }
    }
    std::unique_ptr<BandNorms> norms;
    const double gains[2] = {h.detail_gain[0], h.detail_gain[1]};
    if (keep < 1) norms = std::make_unique<BandNorms>(scheme, h.padded_width, h.padded_height, h.levels, gains);
    const int ow = req.width << req.levels_up, oh = req.height << req.levels_up;
    const size_t osize = static_cast<size_t>(ow) * oh;
    thread_local std::vector<int32_t> out;
    out.resize(osize * C);
    {
      // A one-off window: the tiles it covers only the top of are decoded
      // only that far (the bands of reconstruct_bands.h, which go on to
      // the rest of them, prefetch whole tiles).
      std::vector<int> channels(C);
      for (int c = 0; c < C; ++c) channels[c] = c;
      store.prefetch(part, channels, roi.footprint(req, context != nullptr), /*top_rows_only=*/true);
    }
    // Each channel's threshold from its whole window, before it is split.
    std::vector<double> thresholds(C);
    if (norms)
      for (int c = 0; c < C; ++c)
        thresholds[c] = window_threshold(IntegerStoreSource(store, part, c), roi.footprint(req, context != nullptr),
                                         *norms, keep);
    // Channels, each in two halves of its rows (a window is the crop of any
    // larger one, wavelet/roi.h: the halves give the very samples), on all
    // cores: jobs taken in turn, so that 3 channels keep 2 cores busy to
    // the end. Each thread has its own reconstructor (reconstructor()),
    // whose buffers stay warm for the next window: so only for windows up
    // to kParallelSamples (a viewer's closeup, not a whole level, which
    // would leave each pool thread holding buffers of the level's size).
    constexpr size_t kParallelSamples = size_t{1} << 20;
    const bool parallel = osize <= kParallelSamples && hardware_threads() > 1;
    const int halves = parallel && req.height >= 8 ? 2 : 1;
    const int jobs = C * halves;
    const int threads = parallel ? std::min(jobs, hardware_threads()) : 1;
    std::atomic<int> next{0};
    // Through pointers: in the pool's threads, `out` and `ctx` would name
    // those threads' own thread_local buffers.
    int32_t* const out_data = out.data();
    const int32_t* const ctx_data = ctx.data();
    parallel_for(threads, threads, [&](int, int) {
      RoiReconstructor<int32_t>& r = reconstructor<int32_t>(scheme, h.padded_width, h.padded_height, h.levels);
      for (int j; (j = next.fetch_add(1, std::memory_order_relaxed)) < jobs;) {
        const int c = j / halves, k = j % halves;
        RoiRequest sub = req;
        sub.y = req.y + req.height * k / halves;
        sub.height = req.y + req.height * (k + 1) / halves - sub.y;
        const IntegerStoreSource all(store, part, c);
        std::optional<ThresholdedSource<int32_t>> some;
        if (norms) some.emplace(all, *norms, thresholds[c]);
        const CoefficientSource<int32_t>& src = some ? static_cast<const CoefficientSource<int32_t>&>(*some) : all;
        const size_t first_row = static_cast<size_t>(sub.y - req.y) << req.levels_up;
        const PlaneView<int32_t> o{out_data + c * osize + first_row * ow, ow, ow, sub.height << req.levels_up};
        if (context) r.reconstruct(src, sub, PlaneView<const int32_t>{ctx_data + c * csize, cw, cw, ch}, o);
        else r.reconstruct(src, sub, o);
      }
    });
    if (h.color != ColorTransform::kNone) inverse_color(h.color, out.data(), out.data() + osize, out.data() + 2 * osize, osize);
    Image img;
    img.channel_names = h.channels;
    img.pixel_type = h.pixel_type;
    img.width = ow;
    img.height = oh;
    img.planes.assign(out.begin(), out.end());
    // Kept warm for the next window, but not the size of a whole image.
    constexpr size_t kKeep = (64u << 20) / sizeof(int32_t);
    if (out.capacity() > kKeep) std::vector<int32_t>().swap(out);
    if (ctx.capacity() > kKeep) std::vector<int32_t>().swap(ctx);
    return img;
  });
}

bool integer_part(const StoreReader& store, int part) {
  return store.header(part).transform == TransformKind::kInteger;
}
}  // namespace

Image reconstruct_roi(const TransformData& t, const RoiRequest& req, const std::string& source) {
  const TransformHeader& h = t.header;
  if (h.layout != Layout::kBalanced) throw IoError(source, "query windows need a balanced-layout transform");
  Image img = reconstruct_window(h, req, source, [&](int c) {
    return std::make_unique<PlaneSource<float>>(
        PlaneView<const float>{t.plane(c), h.padded_width, h.padded_width, h.padded_height});
  });
  img.pixel_type = PixelType::kFloat;
  return img;
}

int part_of_slice(const StoreReader& store, int slice) {
  for (int p = 0; p < store.parts(); ++p)
    if (store.header(p).slice == slice) return p;
  std::string have;
  if (store.parts() > 0)
    have = " (it holds slices " + std::to_string(store.header(0).slice) + "-" +
           std::to_string(store.header(store.parts() - 1).slice) + ")";
  throw IoError(store.name(), "no slice " + std::to_string(slice) + " in this store" + have);
}

Image reconstruct_level(const StoreReader& store, int part, int level, bool crop_to_original) {
  const PartHeader& h = store.header(part);
  if (h.layout != Layout::kBalanced || h.fit != Fit::kPad) {
    // Other layouts (and resampled builds) go through the whole transform.
    TransformData t = read_transform(store, part);
    return reconstruct_level(t, level, 0, store.name());
  }
  if (level < 0 || level > h.levels)
    throw IoError(store.name(), "level " + std::to_string(level) + " is outside 0.." + std::to_string(h.levels));
  const RoiRequest whole{level, 0, 0, h.padded_width >> level, h.padded_height >> level, 0};
  Image full = integer_part(store, part) ? reconstruct_window_integer(store, part, whole, nullptr, 1)
                                         : reconstruct_window(h, whole, store.name(), store_channels(store, part));
  if (!crop_to_original) return full;
  // Crop to the samples covering the original image.
  Image img = full;
  const LevelExtent crop_to = original_extent(h, level);
  img.width = crop_to.width;
  img.height = crop_to.height;
  img.planes.resize(static_cast<size_t>(img.width) * img.height * h.channels.size());
  for (int c = 0; c < img.channels(); ++c)
    crop(PlaneView<const float>{full.plane(c), full.width, full.width, full.height},
         PlaneView<float>{img.plane(c), img.width, img.width, img.height});
  return img;
}

Image reconstruct_roi(const StoreReader& store, int part, const RoiRequest& req, const Image& context, double keep) {
  const PartHeader& h = store.header(part);
  if (h.layout != Layout::kBalanced || h.fit != Fit::kPad) return reconstruct_roi(store, part, req, keep);
  if (context.width != h.padded_width >> req.level || context.height != h.padded_height >> req.level)
    throw IoError(store.name(), "internal: context image is not the whole padded level " + std::to_string(req.level));
  Image img = integer_part(store, part)
                  ? reconstruct_window_integer(store, part, req, &context, keep)
                  : reconstruct_window(h, req, store.name(), store_channels(store, part),
                                       [&](int c) { return context.plane(c); }, keep);
  img.pixel_type = PixelType::kFloat;
  return img;
}

Image reconstruct_roi(const StoreReader& store, int part, const RoiRequest& req, double keep) {
  if (store.header(part).layout != Layout::kBalanced)
    throw IoError(store.name(), "query windows need a balanced-layout store");
  Image img = integer_part(store, part)
                  ? reconstruct_window_integer(store, part, req, nullptr, keep)
                  : reconstruct_window(store.header(part), req, store.name(), store_channels(store, part), nullptr, keep);
  img.pixel_type = PixelType::kFloat;
  return img;
}

}  // namespace lw
