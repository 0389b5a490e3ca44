#include "io/tiff_reader.h"

#include <tiffio.h>

#include <algorithm>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "common/io_error.h"
#include "io/tiff_messages.h"
#include "io/geotiff_tags.h"

namespace lw {
namespace {


bool has_tiff_magic(const std::string& path) {
  char m[4] = {};
  std::ifstream f(path, std::ios::binary);
  if (!f.read(m, 4)) return false;
  const bool ii = m[0] == 'I' && m[1] == 'I' && m[3] == 0 && (m[2] == 42 || m[2] == 43);
  const bool mm = m[0] == 'M' && m[1] == 'M' && m[2] == 0 && (m[3] == 42 || m[3] == 43);
  return ii || mm;
}

template <typename T>
T field(TIFF* tif, ttag_t tag) {
  T v{};
  TIFFGetFieldDefaulted(tif, tag, &v);
  return v;
}

// A tile or strip this reader decodes whole (a file of one huge strip
// stays with OpenImageIO, which reads it as it always did).
constexpr uint64_t kLargestBlock = 256ull << 20;

size_t sample_bytes(PixelType t) { return t == PixelType::kUInt8 ? 1 : t == PixelType::kFloat ? 4 : 2; }

class TiffReader : public ImageFileReader {
 public:
  TiffReader(TIFF* tif, std::string path, std::unique_ptr<std::string> why, const ImageFileInfo& info,
             bool tiled, int strip_rows)
      : tif_(tif), path_(std::move(path)), why_(std::move(why)), info_(info), tiled_(tiled), strip_rows_(strip_rows) {
    channels_ = static_cast<int>(info_.channel_names.size());
    block_.resize(static_cast<size_t>(tiled ? TIFFTileSize64(tif) : TIFFStripSize64(tif)));
  }
  ~TiffReader() override { TIFFClose(tif_); }
  const ImageFileInfo& info() const override { return info_; }
  int subimages() override { return 1; }
  void seek(int subimage) override {
    if (subimage != 0) throw IoError(path_, "cannot read page " + std::to_string(subimage) + ": no such page");
  }
  GeoReference georef() const override { return read_geotiff_tags(path_); }
  void read_rows(int y0, int y1, PixelType type, void* out) override {
    read(y0, y1, 0, info_.width, type, out);
  }
  bool read_tile_columns(int y0, int y1, int x0, int x1, PixelType type, void* out) override {
    if (!tiled_) return false;
    read(y0, y1, x0, x1, type, out);
    return true;
  }

 private:
  // Rows [y0, y1) of columns [x0, x1) into out (x1 - x0 pixels a row), from
  // every tile or strip they touch, each decoded once.
  void read(int y0, int y1, int x0, int x1, PixelType type, void* out) {
    if (y0 < 0 || y1 > info_.height || y0 > y1 || x0 < 0 || x1 > info_.width || x0 >= x1)
      throw IoError(path_, "internal: rows " + std::to_string(y0) + ".." + std::to_string(y1) + ", columns " +
                               std::to_string(x0) + ".." + std::to_string(x1) + " outside the image");
    if (type != info_.pixel_type && is_integer(type))
      throw IoError(path_, "internal: " + std::string(pixel_type_name(info_.pixel_type)) + " samples asked for as " +
                               pixel_type_name(type) + " (the file's type or float only)");
    const size_t out_pixel = channels_ * sample_bytes(type), out_row = static_cast<size_t>(x1 - x0) * out_pixel;
    const int bw = tiled_ ? info_.tile_width : info_.width, bh = tiled_ ? info_.tile_height : strip_rows_;
    for (int by = y0 / bh * bh; by < y1; by += bh) {
      for (int bx = x0 / bw * bw; bx < x1; bx += bw) {
        const uint32_t index = tiled_ ? TIFFComputeTile(tif_, static_cast<uint32_t>(bx), static_cast<uint32_t>(by), 0, 0)
                                      : TIFFComputeStrip(tif_, static_cast<uint32_t>(by), 0);
        decode(index, y0, y1);
        // This block's part of the window.
        const int a = std::max(x0, bx), b = std::min(x1, bx + bw);
        const int r0 = std::max(y0, by), r1 = std::min(y1, by + bh);
        for (int y = r0; y < r1; ++y) {
          const unsigned char* src = block_.data() + (static_cast<size_t>(y - by) * bw + (a - bx)) * pixel_bytes();
          unsigned char* dst = static_cast<unsigned char*>(out) + static_cast<size_t>(y - y0) * out_row +
                               static_cast<size_t>(a - x0) * out_pixel;
          convert(src, static_cast<size_t>(b - a) * channels_, type, dst);
        }
      }
    }
  }

  size_t pixel_bytes() const { return channels_ * sample_bytes(info_.pixel_type); }

  // Tile or strip `index` into block_, unless it is there already.
  void decode(uint32_t index, int y0, int y1) {
    if (index == decoded_) return;
    decoded_ = UINT32_MAX;
    const tmsize_t got = tiled_ ? TIFFReadEncodedTile(tif_, index, block_.data(), static_cast<tmsize_t>(block_.size()))
                                : TIFFReadEncodedStrip(tif_, index, block_.data(), static_cast<tmsize_t>(block_.size()));
    if (got < 0)
      throw IoError(path_, "cannot read rows " + std::to_string(y0) + ".." + std::to_string(y1 - 1) +
                               " (truncated or corrupt): libtiff: " + (why_->empty() ? "cannot decode" : *why_));
    decoded_ = index;
  }

  void convert(const unsigned char* src, size_t n, PixelType type, unsigned char* dst) const {
    if (type == info_.pixel_type) {
      std::memcpy(dst, src, n * sample_bytes(type));
      return;
    }
    float* f = reinterpret_cast<float*>(dst);  // type is float (read() checked)
    const auto widen = [&](auto sample) {
      using S = decltype(sample);
      for (size_t i = 0; i < n; ++i) {
        S v;
        std::memcpy(&v, src + i * sizeof(S), sizeof(S));
        f[i] = static_cast<float>(v);
      }
    };
    switch (info_.pixel_type) {
      case PixelType::kUInt8: widen(uint8_t{}); break;
      case PixelType::kUInt16: widen(uint16_t{}); break;
      case PixelType::kInt16: widen(int16_t{}); break;
      default: widen(float{}); break;
    }
  }

  TIFF* tif_;
  std::string path_;
  std::unique_ptr<std::string> why_;  // libtiff's first error on this file (keep_first_tiff_error writes it)
  ImageFileInfo info_;
  bool tiled_;
  int strip_rows_, channels_ = 1;
  std::vector<unsigned char> block_;  // one decoded tile or strip
  uint32_t decoded_ = UINT32_MAX;     // which
};

// The file's pixel type when this reader takes its sample format, else false.
bool taken_type(int bits, int format, PixelType* t) {
  if (bits == 8 && format == SAMPLEFORMAT_UINT) *t = PixelType::kUInt8;
  else if (bits == 16 && format == SAMPLEFORMAT_UINT) *t = PixelType::kUInt16;
  else if (bits == 16 && format == SAMPLEFORMAT_INT) *t = PixelType::kInt16;
  else if (bits == 32 && format == SAMPLEFORMAT_IEEEFP) *t = PixelType::kFloat;
  else return false;
  return true;
}

}  // namespace

std::unique_ptr<ImageFileReader> open_tiff_file(const std::string& path) {
  if (!has_tiff_magic(path)) return nullptr;
  auto why = std::make_unique<std::string>();
  TIFFOpenOptions* opts = TIFFOpenOptionsAlloc();
  TIFFOpenOptionsSetErrorHandlerExtR(opts, keep_first_tiff_error, why.get());
  TIFFOpenOptionsSetWarningHandlerExtR(opts, drop_tiff_warning, nullptr);
  // "m": read, not memory-map: a mapped file's pages count as the process's
  // memory as they are read (a 32768^2 build peaked at the file's size).
  TIFF* tif = TIFFOpenExt(path.c_str(), "rm", opts);
  TIFFOpenOptionsFree(opts);
  if (!tif) return nullptr;
  const auto refuse = [&]() -> std::unique_ptr<ImageFileReader> {
    TIFFClose(tif);
    return nullptr;
  };
  const uint32_t w = field<uint32_t>(tif, TIFFTAG_IMAGEWIDTH), h = field<uint32_t>(tif, TIFFTAG_IMAGELENGTH);
  const int spp = field<uint16_t>(tif, TIFFTAG_SAMPLESPERPIXEL), bits = field<uint16_t>(tif, TIFFTAG_BITSPERSAMPLE);
  const int format = field<uint16_t>(tif, TIFFTAG_SAMPLEFORMAT), planar = field<uint16_t>(tif, TIFFTAG_PLANARCONFIG);
  const int compression = field<uint16_t>(tif, TIFFTAG_COMPRESSION);
  uint16_t photometric = 0, extra = 0;
  const uint16_t* extra_kinds = nullptr;
  const bool has_photometric = TIFFGetField(tif, TIFFTAG_PHOTOMETRIC, &photometric) == 1;
  TIFFGetFieldDefaulted(tif, TIFFTAG_EXTRASAMPLES, &extra, &extra_kinds);
  ImageFileInfo info;
  const bool grey = spp == 1 && photometric == PHOTOMETRIC_MINISBLACK, rgb = spp == 3 && photometric == PHOTOMETRIC_RGB;
  if (!has_photometric || !(grey || rgb) || extra != 0 || (spp > 1 && planar != PLANARCONFIG_CONTIG) ||
      !taken_type(bits, format, &info.pixel_type) || field<uint32_t>(tif, TIFFTAG_IMAGEDEPTH) > 1 ||
      compression == COMPRESSION_OJPEG || !TIFFIsCODECConfigured(static_cast<uint16_t>(compression)) || w == 0 ||
      h == 0 || w > INT32_MAX || h > INT32_MAX || TIFFNumberOfDirectories(tif) != 1 ||
      (TIFFIsTiled(tif) ? TIFFTileSize64(tif) : TIFFStripSize64(tif)) > kLargestBlock)
    return refuse();
  info.width = static_cast<int>(w);
  info.height = static_cast<int>(h);
  info.channel_names = grey ? std::vector<std::string>{"Y"} : std::vector<std::string>{"R", "G", "B"};
  const bool tiled = TIFFIsTiled(tif) != 0;
  int strip_rows = 0;
  if (tiled) {
    info.tile_width = static_cast<int>(field<uint32_t>(tif, TIFFTAG_TILEWIDTH));
    info.tile_height = static_cast<int>(field<uint32_t>(tif, TIFFTAG_TILELENGTH));
    if (info.tile_width <= 0 || info.tile_height <= 0) return refuse();
  } else {
    strip_rows = static_cast<int>(std::min<uint32_t>(field<uint32_t>(tif, TIFFTAG_ROWSPERSTRIP), h));
    if (strip_rows <= 0) return refuse();
  }
  info.declared_bytes = static_cast<double>(w) * h * spp * bits / 8.0;
  return std::make_unique<TiffReader>(tif, path, std::move(why), info, tiled, strip_rows);
}

}  // namespace lw
