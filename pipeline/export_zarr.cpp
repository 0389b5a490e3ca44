// A store as OME-Zarr 0.4 (https://ngff.openmicroscopy.org/0.4/), which
// napari, QuPath, Neuroglancer and QGIS (GDAL's Zarr driver) open:
//
//   out.zarr/.zgroup               {"zarr_format": 2}
//   out.zarr/.zattrs               {"multiscales": [{version "0.4", axes, datasets}]}
//   out.zarr/K/.zarray             level K: zarr_format 2, chunks 256 in y and x
//                                  (1 in c and z), zlib, dimension_separator "/"
//   out.zarr/K/[c/][z/]yi/xi       one chunk, C order, zlib (edge chunks full
//                                  size, padded with the fill value 0)
//
// Axes, only those that exist: c when the store has several channels, z when
// it has several slices (and no --slice), then y and x. Level K is what
// `lenswave reconstruct --level K` writes: the input's type at level 0
// (|u1, <u2, <i2, <f2, <f4), <f4 above. Its coordinateTransformations map
// array indices to level-0 sample centres times the spacing: a scale of
// level_sampling's 2^K (x original/padded for --fit resample), and a
// translation putting each level-K sample at the centre of mass of the
// level-0 samples its coarse filter averages (level_sampling's phase), so
// the scales overlay where the viewer shows them; z's translation is the
// first slice's index.
//
// Streaming: each level is reconstructed as bands of 256 rows
// (reconstruct_level_bands), each band's chunks compressed and written
// before the next band is made, so memory holds about one band of every
// channel (256 x width floats each) plus the store's tile cache, whatever
// the image's height. The folder is written as a temporary beside `out` and
// renamed into place.
#include "pipeline/export_zarr.h"

#include <zlib.h>

#include <Imath/half.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <numeric>
#include <unistd.h>
#include <vector>

#include "common/io_error.h"
#include "pipeline/export_options.h"
#include "pipeline/reconstruct.h"
#include "pipeline/reconstruct_bands.h"

namespace lw {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kChunk = 256;        // chunk rows and columns; also the band height
constexpr int kZlibLevel = 1;      // fast: an export is read far more than written

// Where level K of a part comes from, in bands of rows: calls `band(img,
// y0)` with rows y0.. of the level (every channel, as wide as the level)
// until the level is done. The one place that reconstructs:
// reconstruct_level_bands (pipeline/reconstruct_bands.h), bit-identical to
// reconstruct_level stacked, in memory bounded by the band.
void level_bands(const StoreReader& store, int part, int level, int rows,
                 const std::function<void(const Image& band, int y0)>& band) {
  reconstruct_level_bands(store, part, level, rows, [&](int y0, const Image& b) { band(b, y0); });
}

// A level's samples on disk: zarr's dtype and how one float becomes it (as
// write_image converts level 0 to the input's type: rounded, clamped).
struct SampleType {
  const char* dtype;
  int bytes;
};

SampleType sample_type(PixelType t, int level) {
  if (level > 0) return {"<f4", 4};
  switch (t) {
    case PixelType::kUInt8: return {"|u1", 1};
    case PixelType::kUInt16: return {"<u2", 2};
    case PixelType::kInt16: return {"<i2", 2};
    case PixelType::kHalf: return {"<f2", 2};
    case PixelType::kFloat: return {"<f4", 4};
  }
  return {"<f4", 4};
}

// Little-endian bytes of v as level `level` of a `t` image stores it.
void put_sample(float v, PixelType t, int level, unsigned char* dst) {
  const auto put_le = [dst](auto x) {
    using U = decltype(x);
    for (size_t i = 0; i < sizeof(U); ++i) dst[i] = static_cast<unsigned char>(x >> (8 * i));
  };
  if (level == 0 && is_integer(t)) {
    const double r = std::clamp(std::nearbyint(static_cast<double>(v)), pixel_type_min(t), pixel_type_max(t));
    if (t == PixelType::kUInt8) *dst = static_cast<unsigned char>(r);
    else if (t == PixelType::kUInt16) put_le(static_cast<uint16_t>(r));
    else put_le(static_cast<uint16_t>(static_cast<int16_t>(r)));
  } else if (level == 0 && t == PixelType::kHalf) {
    put_le(static_cast<uint16_t>(Imath::half(v).bits()));
  } else {
    uint32_t bits = 0;
    std::memcpy(&bits, &v, 4);
    put_le(bits);
  }
}

// The parts exported, in slice order: all of them or the one `slice` names.
std::vector<int> exported_parts(const StoreReader& store, int slice) {
  if (slice >= 0) return {part_of_slice(store, slice)};
  std::vector<int> parts(store.parts());
  std::iota(parts.begin(), parts.end(), 0);
  std::sort(parts.begin(), parts.end(), [&](int a, int b) { return store.header(a).slice < store.header(b).slice; });
  for (size_t i = 1; i < parts.size(); ++i)
    if (store.header(parts[i]).slice != store.header(parts[i - 1]).slice + 1)
      throw IoError(store.name(), "export: slices " + std::to_string(store.header(parts[i - 1]).slice) + " and " +
                                      std::to_string(store.header(parts[i]).slice) +
                                      " are not consecutive; export one with --slice");
  return parts;
}

// The geometry every exported array shares.
struct ZarrAxes {
  bool has_c = false, has_z = false;
  int channels = 1, depth = 1;
};

// One level's array: its size and how a sample is written.
struct LevelArray {
  int level = 0, width = 0, height = 0;
  SampleType type;
};

std::vector<long long> shape_of(const ZarrAxes& l, long long height, long long width) {
  std::vector<long long> s;
  if (l.has_c) s.push_back(l.channels);
  if (l.has_z) s.push_back(l.depth);
  s.push_back(height);
  s.push_back(width);
  return s;
}

json zarray(const ZarrAxes& l, const LevelArray& a) {
  std::vector<long long> chunks = shape_of(l, kChunk, kChunk);
  for (size_t i = 0; i + 2 < chunks.size(); ++i) chunks[i] = 1;
  const bool is_float = a.type.dtype[1] == 'f';
  return json{{"zarr_format", 2},
              {"shape", shape_of(l, a.height, a.width)},
              {"chunks", chunks},
              {"dtype", a.type.dtype},
              {"compressor", {{"id", "zlib"}, {"level", kZlibLevel}}},
              {"fill_value", is_float ? json(0.0) : json(0)},
              {"order", "C"},
              {"filters", nullptr},
              {"dimension_separator", "/"}};
}

json zattrs(const StoreReader& store, const std::vector<int>& parts, const ZarrAxes& l, int levels,
            const std::string& name) {
  const PartHeader& h = store.header(parts.front());
  json axes = json::array();
  if (l.has_c) axes.push_back({{"name", "c"}, {"type", "channel"}});
  if (l.has_z) axes.push_back({{"name", "z"}, {"type", "space"}});
  axes.push_back({{"name", "y"}, {"type", "space"}});
  axes.push_back({{"name", "x"}, {"type", "space"}});
  json datasets = json::array();
  for (int k = 0; k <= levels; ++k) {
    const LevelSampling s = level_sampling(h, k);
    // Centre of level-K sample 0 in level-0 sample indices (centre
    // convention): level_sampling gives its corner in corner coordinates.
    const double tx = s.offset_x + 0.5 * s.scale_x - 0.5, ty = s.offset_y + 0.5 * s.scale_y - 0.5;
    std::vector<double> scale, translation;
    if (l.has_c) scale.push_back(1), translation.push_back(0);
    if (l.has_z) scale.push_back(h.spacing[2]), translation.push_back(h.slice * static_cast<double>(h.spacing[2]));
    scale.push_back(s.scale_y * h.spacing[1]);
    scale.push_back(s.scale_x * h.spacing[0]);
    translation.push_back(ty * h.spacing[1]);
    translation.push_back(tx * h.spacing[0]);
    json transforms = json::array({{{"type", "scale"}, {"scale", scale}}});
    if (std::any_of(translation.begin(), translation.end(), [](double v) { return v != 0; }))
      transforms.push_back({{"type", "translation"}, {"translation", translation}});
    datasets.push_back({{"path", std::to_string(k)}, {"coordinateTransformations", transforms}});
  }
  json channels = json::array();
  for (const std::string& c : h.channels) channels.push_back({{"label", c}});
  return json{{"multiscales", json::array({{{"version", "0.4"},
                                             {"name", name},
                                             {"axes", axes},
                                             {"datasets", datasets},
                                             {"type", "lenswave " + h.filter},
                                             {"metadata", {{"filter", h.filter}, {"levels", h.levels},
                                                           {"channels", h.channels}}}}})}};
}

void write_file(const fs::path& p, const void* data, size_t n, const std::string& out) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(static_cast<const char*>(data), static_cast<std::streamsize>(n));
  f.close();
  if (!f) throw IoError(out, "cannot write " + p.lexically_relative(fs::path(out).parent_path()).string());
}

void write_json(const fs::path& p, const json& j, const std::string& out) {
  const std::string text = j.dump(2) + "\n";
  write_file(p, text.data(), text.size(), out);
}

// Writes one band of level `a` (rows y0.., every channel) of slice z as its
// chunks: the band is one chunk row, kChunk high (the last one padded).
void write_band(const fs::path& level_dir, const ZarrAxes& l, const LevelArray& a, const Image& band, int y0, int z,
                PixelType input_type, const std::string& out) {
  const int cy = y0 / kChunk;
  const size_t chunk_bytes = static_cast<size_t>(kChunk) * kChunk * a.type.bytes;
  std::vector<unsigned char> raw(chunk_bytes), packed(compressBound(static_cast<uLong>(chunk_bytes)));
  for (int c = 0; c < band.channels(); ++c) {
    fs::path row_dir = level_dir;
    if (l.has_c) row_dir /= std::to_string(c);
    if (l.has_z) row_dir /= std::to_string(z);
    row_dir /= std::to_string(cy);
    fs::create_directories(row_dir);
    for (int cx = 0; cx * kChunk < a.width; ++cx) {
      std::fill(raw.begin(), raw.end(), 0);
      const int x0 = cx * kChunk, w = std::min(kChunk, a.width - x0);
      for (int y = 0; y < band.height; ++y) {
        const float* src = band.plane(c) + static_cast<size_t>(y) * band.width + x0;
        unsigned char* dst = raw.data() + static_cast<size_t>(y) * kChunk * a.type.bytes;
        for (int x = 0; x < w; ++x) put_sample(src[x], input_type, a.level, dst + static_cast<size_t>(x) * a.type.bytes);
      }
      uLongf n = static_cast<uLongf>(packed.size());
      if (compress2(packed.data(), &n, raw.data(), static_cast<uLong>(raw.size()), kZlibLevel) != Z_OK)
        throw IoError(out, "zlib could not compress a chunk");
      write_file(row_dir / std::to_string(cx), packed.data(), n, out);
    }
  }
}

// The temporary folder beside `out`, removed unless committed.
class TempFolder {
 public:
  explicit TempFolder(const std::string& out)
      : final_(fs::path(out)),
        temp_(final_.parent_path() / ("." + final_.filename().string() + ".tmp-" + std::to_string(getpid()))) {
    std::error_code ec;
    fs::remove_all(temp_, ec);
    fs::create_directories(temp_, ec);
    if (ec) throw IoError(out, "cannot create the folder: " + ec.message());
  }
  ~TempFolder() {
    std::error_code ec;
    if (!committed_) fs::remove_all(temp_, ec);
  }
  const fs::path& path() const { return temp_; }
  // Renames the folder into place; a previous export there (a folder with a
  // .zgroup) is replaced, anything else is refused before writing starts.
  void commit() {
    std::error_code ec;
    fs::path old;
    if (fs::exists(final_)) {
      old = final_.parent_path() / ("." + final_.filename().string() + ".old-" + std::to_string(getpid()));
      fs::remove_all(old, ec);
      fs::rename(final_, old, ec);
      if (ec) throw IoError(final_.string(), "cannot replace it: " + ec.message());
    }
    fs::rename(temp_, final_, ec);
    if (ec) {
      if (!old.empty()) fs::rename(old, final_);
      throw IoError(final_.string(), "cannot rename the export into place: " + ec.message());
    }
    committed_ = true;
    if (!old.empty()) fs::remove_all(old, ec);
  }

 private:
  fs::path final_, temp_;
  bool committed_ = false;
};

}  // namespace

void export_ome_zarr(const StoreReader& store, const std::string& out_arg, const ExportOptions& o) {
  fs::path out_path(out_arg);
  while (!out_path.has_filename() && out_path.has_parent_path() && out_path != out_path.parent_path())
    out_path = out_path.parent_path();  // "out.zarr/" names the folder out.zarr
  const std::string out = out_path.string();
  if (fs::exists(out) && !(fs::is_directory(out) && fs::exists(fs::path(out) / ".zgroup")))
    throw IoError(out, "exists and is not an OME-Zarr folder; remove it or choose another name");
  const std::vector<int> parts = exported_parts(store, o.slice);
  const PartHeader& h = store.header(parts.front());
  ZarrAxes l;
  l.channels = static_cast<int>(h.channels.size());
  l.depth = static_cast<int>(parts.size());
  l.has_c = l.channels > 1;
  l.has_z = l.depth > 1;

  std::vector<LevelArray> arrays;
  double total = 0;
  for (int k = 0; k <= h.levels; ++k) {
    LevelArray a;
    a.level = k;
    a.type = sample_type(h.pixel_type, k);
    const LevelExtent e = reconstructed_extent(h, k);
    a.width = e.width;
    a.height = e.height;
    arrays.push_back(a);
    total += static_cast<double>(a.width) * a.height * l.depth;
  }

  TempFolder tmp(out);
  const std::string name = fs::path(store.name()).stem().string();
  write_json(tmp.path() / ".zgroup", json{{"zarr_format", 2}}, out);
  write_json(tmp.path() / ".zattrs", zattrs(store, parts, l, h.levels, name), out);
  double done = 0;
  for (const LevelArray& a : arrays) {
    const fs::path level_dir = tmp.path() / std::to_string(a.level);
    fs::create_directories(level_dir);
    write_json(level_dir / ".zarray", zarray(l, a), out);
    for (size_t z = 0; z < parts.size(); ++z)
      level_bands(store, parts[z], a.level, kChunk, [&](const Image& band, int y0) {
        if (band.width != a.width || y0 + band.height > a.height)
          throw IoError(store.name(), "export: level " + std::to_string(a.level) + " is " +
                                          std::to_string(band.width) + " wide, not " + std::to_string(a.width));
        write_band(level_dir, l, a, band, y0, static_cast<int>(z), h.pixel_type, out);
        done += static_cast<double>(band.width) * band.height;
        if (o.progress) o.progress(done / total);
      });
  }
  tmp.commit();
}

}  // namespace lw
