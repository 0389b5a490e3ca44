#include "pipeline/export_cog.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>

#include "common/atomic_file.h"
#include "common/io_error.h"
#include "io/gdal_io.h"
#include "pipeline/reconstruct.h"

namespace lw {
namespace {

// Calls `rows(y0, count, planes)` for level `level` of `part`, top to
// bottom, in bands of rows: planes are the channels, each count x width
// samples. The one place that reconstructs a level for the export: today
// reconstruct_level (the whole level at once); a banded reconstruction
// streams it without changing the callers.
void for_each_level_band(const StoreReader& store, int part, int level, int band_rows,
                         const std::function<void(int, int, int, const std::vector<const float*>&)>& rows) {
  const Image img = reconstruct_level(store, part, level);
  for (int y0 = 0; y0 < img.height; y0 += band_rows) {
    const int count = std::min(band_rows, img.height - y0);
    std::vector<const float*> planes;
    for (int c = 0; c < img.channels(); ++c) planes.push_back(img.plane(c) + static_cast<size_t>(y0) * img.width);
    rows(y0, count, img.width, planes);
  }
}

template <class T>
void convert(const float* src, size_t n, PixelType type, T* dst) {
  if (!is_integer(type)) {
    for (size_t i = 0; i < n; ++i) dst[i] = static_cast<T>(src[i]);
    return;
  }
  const float lo = static_cast<float>(pixel_type_min(type)), hi = static_cast<float>(pixel_type_max(type));
  for (size_t i = 0; i < n; ++i) dst[i] = static_cast<T>(std::clamp(std::nearbyint(src[i]), lo, hi));
}

}  // namespace

void export_cog(const StoreReader& store, const std::string& out, const ExportOptions& o) {
  int slice = o.slice;
  if (slice < 0) {
    if (store.header(0).slice_count > 1)
      throw IoError(store.name(), "holds " + std::to_string(store.header(0).slice_count) +
                                      " slices and a GeoTIFF one: give --slice");
    slice = 0;
  }
  const int part = part_of_slice(store, slice);
  const PartHeader& h = store.header(part);
  const PixelType type = is_integer(h.pixel_type) ? h.pixel_type : PixelType::kFloat;
  const int channels = static_cast<int>(h.channels.size());

  AtomicFile file(out), scratch(out + ".scratch.tif");  // the scratch is never committed: removed at the end
  CogSpec spec;
  spec.width = h.original_width;
  spec.height = h.original_height;
  spec.bands = channels;
  spec.type = type;
  spec.overviews = h.levels;
  spec.tile_size = o.tile_size;
  spec.compression = o.compression;
  spec.geo = h.geo.valid ? &h.geo : nullptr;
  spec.scratch = scratch.temp_path();
  auto cog = gdal_backend().create_cog(spec);

  // Sizes first: GDAL's overviews must be the store's levels.
  double total = 0, done = 0;
  for (int k = 0; k <= h.levels; ++k) {
    int w, hh;
    cog->level_size(k, &w, &hh);
    const LevelExtent e = k == 0 ? LevelExtent{h.original_width, h.original_height} : original_extent(h, k);
    if (w != e.width || hh != e.height)
      throw IoError(store.name(), "level " + std::to_string(k) + " is " + std::to_string(e.width) + "x" +
                                      std::to_string(e.height) + " but GDAL's overview " + std::to_string(w) + "x" +
                                      std::to_string(hh) + " (a --fit resample store cannot be a COG)");
    total += static_cast<double>(w) * hh;
  }
  const auto report = [&](double f) {
    if (o.progress) o.progress(f);
  };
  report(0);
  const int band_rows = o.tile_size;
  std::vector<unsigned char> buffer;
  for (int k = 0; k <= h.levels; ++k) {
    for_each_level_band(store, part, k, band_rows, [&](int y0, int rows, int width, const std::vector<const float*>& planes) {
      const size_t n = static_cast<size_t>(rows) * width;
      for (int c = 0; c < channels; ++c) {
        switch (type) {
          case PixelType::kUInt8: buffer.resize(n); convert(planes[c], n, type, buffer.data()); break;
          case PixelType::kUInt16:
            buffer.resize(n * 2);
            convert(planes[c], n, type, reinterpret_cast<uint16_t*>(buffer.data()));
            break;
          case PixelType::kInt16:
            buffer.resize(n * 2);
            convert(planes[c], n, type, reinterpret_cast<int16_t*>(buffer.data()));
            break;
          default:
            buffer.resize(n * 4);
            convert(planes[c], n, type, reinterpret_cast<float*>(buffer.data()));
            break;
        }
        cog->write(k, c, y0, rows, buffer.data());
      }
      done += static_cast<double>(n);
      report(0.5 * done / total);
    });
  }
  // Copying into the COG layout is about as much work again.
  cog->finish(file.temp_path(), [&](double f) { report(0.5 + 0.5 * f); });
  file.commit();
  report(1);
}

}  // namespace lw
