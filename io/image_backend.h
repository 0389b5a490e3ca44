// Image files through OpenImageIO, behind a small interface so that only the
// commands that read or write a plain image pay for loading it: Debian's
// libOpenImageIO pulls in ~260 shared libraries (~230 ms and ~130 MiB at
// start-up), while stores are read with OpenEXR and Lenswave's own code.
// The implementation lives in the module liblenswave_oiio.so
// (io/oiio_backend.cpp), loaded on the first call to image_backend().
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "common/georef.h"
#include "common/image.h"

namespace lw {

struct ImageFileInfo {
  int width = 0, height = 0, depth = 1;
  std::vector<std::string> channel_names;  // one per channel; "C<i>" where the file names none
  PixelType pixel_type = PixelType::kFloat;
  std::string unsupported_type;  // the file's sample type when it is none of PixelType's, else ""
  int tile_width = 0, tile_height = 0;  // 0 for scanline files
  // Bytes the pixels of one subimage take decoded at the file's own sample
  // size (width x height x channels x bytes per sample).
  double declared_bytes = 0;
};

// One open image file: its first subimage, or the one seek() chose.
class ImageFileReader {
 public:
  virtual ~ImageFileReader() = default;
  virtual const ImageFileInfo& info() const = 0;
  virtual int subimages() = 0;            // pages of a multi-page file (1 for most)
  virtual void seek(int subimage) = 0;    // throws IoError
  // The file's georeferencing (valid for a GeoTIFF), read when asked: a
  // stack's slices after the first never need it.
  virtual GeoReference georef() const = 0;
  // Rows [y0, y1) of the current subimage, every channel, interleaved
  // (pixel after pixel), as `type` without normalisation: uint8, uint16,
  // int16, or float for half and float. Throws IoError.
  virtual void read_rows(int y0, int y1, PixelType type, void* out) = 0;
  // Tiled files: rows [y0, y1) of columns [x0, x1) only (x0 a multiple of
  // the tile width, x1 too or the width), decoding only the tiles there;
  // out as read_rows', x1 - x0 pixels a row. False for other files.
  virtual bool read_tile_columns(int y0, int y1, int x0, int x1, PixelType type, void* out) {
    (void)y0, (void)y1, (void)x0, (void)x1, (void)type, (void)out;
    return false;
  }
};

// What a written image holds, interleaved (pixel after pixel).
struct ImageFileWrite {
  int width = 0, height = 0;
  std::vector<std::string> channel_names;
  PixelType type = PixelType::kUInt8;  // the file's sample type
  const void* pixels = nullptr;  // width x height x channels samples: of `type` for integers, float otherwise
  const GeoReference* geo = nullptr;  // written as GeoTIFF tags (set for TIFF files only)
};

// An image file being written scanline band by scanline band, top to
// bottom (see ImageBackend::create).
class ImageRowSink {
 public:
  virtual ~ImageRowSink() = default;
  // Rows [y0, y1), y0 the first row not yet written: interleaved samples of
  // the file's type for integers, float otherwise. Throws IoError.
  virtual void write_rows(int y0, int y1, const void* pixels) = 0;
  // After the last row: closes the file, then adds the GeoTIFF tags.
  // Throws IoError.
  virtual void close() = 0;
};

class ImageBackend {
 public:
  virtual ~ImageBackend() = default;
  // Opens `path` for reading. Throws IoError with the library's reason.
  virtual std::unique_ptr<ImageFileReader> open(const std::string& path) const = 0;
  // Writes `file` (the format chosen by its extension); `shown` names it in
  // errors. Throws IoError.
  virtual void write(const std::string& file, const std::string& shown, const ImageFileWrite& image) const = 0;
  // Opens `file` for writing rows as `image` describes (image.pixels
  // unused), with the same metadata write() gives; a TIFF of more than
  // ~4 GiB of samples is a BigTIFF. Throws IoError.
  virtual std::unique_ptr<ImageRowSink> create(const std::string& file, const std::string& shown,
                                               const ImageFileWrite& image) const = 0;
  // Resizes one w x h float plane to nw x nh (OIIO's default filter).
  virtual std::vector<float> resize(const float* src, int w, int h, int nw, int nh) const = 0;
  // The same by bands of rows, bit-identical (the filter has a small
  // support): output rows [y0, y1) of that resize read source rows
  // [*sy0, *sy1) alone (resize_source_rows); resize_rows computes them from
  // `src`, those source rows (row sy0 first), into `out` ((y1 - y0) x nw).
  virtual void resize_source_rows(int w, int h, int nw, int nh, int y0, int y1, int* sy0, int* sy1) const = 0;
  virtual void resize_rows(const float* src, int w, int h, int sy0, int sy1, int nw, int nh, int y0, int y1,
                           float* out) const = 0;
  // File extensions OpenImageIO reads, lower case, without dots.
  virtual std::vector<std::string> extensions() const = 0;
};

// The OpenImageIO backend, loaded on first use from (in order) the file
// named by $LENSWAVE_OIIO_MODULE, the executable's folder, ../lib/lenswave
// beside it, the folder of the shared library holding this code (a Python
// extension), and the build tree. Throws IoError naming liblenswave_oiio.so
// when it cannot be loaded.
const ImageBackend& image_backend();

}  // namespace lw

// The module's one exported symbol.
extern "C" const lw::ImageBackend* lenswave_oiio_backend();
