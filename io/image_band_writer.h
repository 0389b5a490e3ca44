// Image files written band of rows by band of rows, so that an image larger
// than memory can be written: OpenEXR directly for .exr (scanline blocks,
// PIZ, as write_image), grey and RGB TIFF with libtiff directly
// (io/tiff_row_sink.h: strips, BigTIFF past ~3.5 GiB, no OpenImageIO
// start-up), every other format through OpenImageIO's scanline writes (PNG
// row by row through libpng). The file holds what write_image(path, whole,
// type, geo) would: same samples, channel names, compression and GeoTIFF
// tags.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "common/atomic_file.h"
#include "common/georef.h"
#include "common/image.h"
#include "io/image_backend.h"

namespace lw {

class ImageBandWriter {
 public:
  // A width x height image of `type` (integers rounded and clamped, as
  // write_image) with these channels, into a temporary beside `path`.
  // `geo` is copied and written into .tif/.tiff outputs. Throws IoError
  // (a format that cannot hold floats, an uncreatable file).
  ImageBandWriter(const std::string& path, int width, int height, std::vector<std::string> channel_names,
                  PixelType type, const GeoReference* geo = nullptr);
  ~ImageBandWriter();  // without commit(): the temporary is removed
  ImageBandWriter(const ImageBandWriter&) = delete;
  ImageBandWriter& operator=(const ImageBandWriter&) = delete;

  // The next band.height rows (band.width == width, the same channels).
  // Throws IoError.
  void write(const Image& band);
  int rows_written() const { return next_row_; }
  // After the last row: closes and renames into place. Throws IoError
  // (also when rows are missing).
  void commit();

  class Sink;  // the format's writer (image_band_writer.cpp)

 private:
  std::string path_;
  int width_, height_;
  std::vector<std::string> channels_;
  PixelType type_;
  AtomicFile file_;
  std::unique_ptr<Sink> sink_;
  int next_row_ = 0;
};

}  // namespace lw
