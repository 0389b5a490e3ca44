#include "io/tiff_row_sink.h"

#include <tiffio.h>

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <vector>

#include "common/io_error.h"
#include "io/tiff_messages.h"
#include "io/geotiff_tags.h"

namespace lw {
namespace {

constexpr int kRowsPerStrip = 32;  // as OpenImageIO's TIFF writer
// Deflate level 1: on the 4096x2048 RGB mosaic libdeflate's level 6 was 64%
// of `reconstruct -o x.tif` (writing 7.38 MB; level 3: 7.81 MB, level 1:
// 8.31 MB at about a tenth of level 6's time, bench/throughput_vs_htj2k.sh).
// An output image is written to be read on: speed over the last 12%.
constexpr int kDeflateLevel = 1;

size_t sample_bytes(PixelType t) { return is_integer(t) ? pixel_type_bits(t) / 8 : sizeof(float); }


class TiffRowSink : public ImageRowSink {
 public:
  TiffRowSink(const std::string& file, const std::string& shown, const ImageFileWrite& im)
      : file_(file), shown_(shown), width_(im.width), height_(im.height),
        channels_(static_cast<int>(im.channel_names.size())), type_(im.type) {
    if (im.geo && im.geo->valid) geo_ = *im.geo;
    const double bytes = static_cast<double>(im.width) * im.height * channels_ * sample_bytes(type_);
    TIFFOpenOptions* opts = TIFFOpenOptionsAlloc();
    TIFFOpenOptionsSetErrorHandlerExtR(opts, keep_first_tiff_error, &why_);
    TIFFOpenOptionsSetWarningHandlerExtR(opts, drop_tiff_warning, nullptr);
    tif_ = TIFFOpenExt(file.c_str(), bytes > 3.5 * (1ull << 30) ? "w8" : "w", opts);
    TIFFOpenOptionsFree(opts);
    if (!tif_) fail("cannot create the file");
    const bool grey = channels_ == 1;
    bool ok = TIFFSetField(tif_, TIFFTAG_IMAGEWIDTH, static_cast<uint32_t>(width_)) == 1;
    ok &= TIFFSetField(tif_, TIFFTAG_IMAGELENGTH, static_cast<uint32_t>(height_)) == 1;
    ok &= TIFFSetField(tif_, TIFFTAG_SAMPLESPERPIXEL, static_cast<uint16_t>(channels_)) == 1;
    ok &= TIFFSetField(tif_, TIFFTAG_BITSPERSAMPLE, static_cast<uint16_t>(8 * sample_bytes(type_))) == 1;
    ok &= TIFFSetField(tif_, TIFFTAG_SAMPLEFORMAT,
                       static_cast<uint16_t>(type_ == PixelType::kInt16 ? SAMPLEFORMAT_INT
                                             : is_integer(type_)        ? SAMPLEFORMAT_UINT
                                                                        : SAMPLEFORMAT_IEEEFP)) == 1;
    ok &= TIFFSetField(tif_, TIFFTAG_PHOTOMETRIC, static_cast<uint16_t>(grey ? PHOTOMETRIC_MINISBLACK : PHOTOMETRIC_RGB)) == 1;
    ok &= TIFFSetField(tif_, TIFFTAG_PLANARCONFIG, static_cast<uint16_t>(PLANARCONFIG_CONTIG)) == 1;
    ok &= TIFFSetField(tif_, TIFFTAG_ORIENTATION, static_cast<uint16_t>(ORIENTATION_TOPLEFT)) == 1;
    ok &= TIFFSetField(tif_, TIFFTAG_COMPRESSION, static_cast<uint16_t>(COMPRESSION_ADOBE_DEFLATE)) == 1;
    ok &= TIFFSetField(tif_, TIFFTAG_PREDICTOR,
                       static_cast<uint16_t>(is_integer(type_) ? PREDICTOR_HORIZONTAL : PREDICTOR_FLOATINGPOINT)) == 1;
    ok &= TIFFSetField(tif_, TIFFTAG_ZIPQUALITY, kDeflateLevel) == 1;
    ok &= TIFFSetField(tif_, TIFFTAG_ROWSPERSTRIP, static_cast<uint32_t>(kRowsPerStrip)) == 1;
    // No DateTime tag (OpenImageIO stamps one): the same pixels give the same
    // file, whenever and however (whole or by bands) they are written.
    if (!ok) fail("cannot set up the TIFF directory");
    row_bytes_ = static_cast<size_t>(width_) * channels_ * sample_bytes(type_);
    strip_.resize(row_bytes_ * std::min(kRowsPerStrip, height_));
  }
  ~TiffRowSink() override {
    if (tif_) TIFFClose(tif_);  // without close(): the caller removes the temporary
  }

  // Rows are gathered into whole strips: TIFFWriteEncodedStrip compresses a
  // strip in one call, which libtiff hands to libdeflate (several times
  // zlib's speed at the same level; scanline writes would go through zlib).
  void write_rows(int y0, int y1, const void* pixels) override {
    const auto* src = static_cast<const unsigned char*>(pixels);
    for (int y = y0; y < y1;) {
      const int strip = y / kRowsPerStrip, in_strip = y - strip * kRowsPerStrip;
      const int strip_rows = std::min(kRowsPerStrip, height_ - strip * kRowsPerStrip);
      const int n = std::min(y1 - y, strip_rows - in_strip);
      std::memcpy(strip_.data() + in_strip * row_bytes_, src + static_cast<size_t>(y - y0) * row_bytes_, n * row_bytes_);
      y += n;
      if (in_strip + n == strip_rows &&
          TIFFWriteEncodedStrip(tif_, static_cast<uint32_t>(strip), strip_.data(),
                                static_cast<tmsize_t>(strip_rows * row_bytes_)) < 0)
        fail("cannot write rows " + std::to_string(strip * kRowsPerStrip) + ".." +
             std::to_string(strip * kRowsPerStrip + strip_rows - 1));
    }
  }
  void close() override {
    // TIFFClose reports nothing: flush the directory first, where a full
    // disk shows.
    const bool ok = TIFFFlush(tif_) == 1;
    TIFFClose(tif_);
    tif_ = nullptr;
    if (!ok) fail("cannot write");
    if (geo_.valid) write_geotiff_tags(file_, shown_, geo_);
  }

 private:
  [[noreturn]] void fail(const std::string& what) {
    throw IoError(shown_, what + (why_.empty() ? "" : ": libtiff: " + why_));
  }

  std::string file_, shown_;
  int width_, height_, channels_;
  PixelType type_;
  GeoReference geo_;
  std::string why_;  // libtiff's first error (keep_first_tiff_error)
  TIFF* tif_ = nullptr;
  size_t row_bytes_ = 0;
  std::vector<unsigned char> strip_;
};

}  // namespace

bool tiff_row_sink_takes(const ImageFileWrite& image) {
  const size_t c = image.channel_names.size();
  return (c == 1 || c == 3) && image.type != PixelType::kHalf;
}

std::unique_ptr<ImageRowSink> create_tiff_row_sink(const std::string& file, const std::string& shown,
                                                   const ImageFileWrite& image) {
  return std::make_unique<TiffRowSink>(file, shown, image);
}

}  // namespace lw
