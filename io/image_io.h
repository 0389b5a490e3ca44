// Image files in and out: OpenEXR directly for .exr outputs, every other
// format through OpenImageIO (io/image_backend.h, loaded on first use).
#pragma once
#include <memory>
#include <string>

#include "common/georef.h"
#include "common/image.h"
#include "io/image_backend.h"

namespace lw {

// Opens an image file for reading (PGM/PPM with libnetpbm, grey and RGB PNG
// with libpng, where they read what OIIO would: io/pnm_reader.h,
// io/png_reader.h), after the checks that give a one-line
// reason: no such file, a folder, unreadable, empty (0 bytes), not an image
// OpenImageIO can read, an unsupported sample type, or a file whose data
// cannot hold the pixels it declares (see plausible_size). Throws IoError.
std::unique_ptr<ImageFileReader> open_image_file(const std::string& path);

// Refuses a file of `file_bytes` that declares `declared_bytes` of decoded
// pixels beyond what any of its codecs can expand to: no lossless codec
// Lenswave's formats use expands more than deflate's 1032:1 (PNG, TIFF
// deflate, EXR zip), PackBits' 64:1 or LZW's ~2730:1 on constant data, so
// more than 4096 x the file size (plus 64 KiB of slack for tiny images) is
// refused before any pixel is read. Throws IoError naming `path`.
void check_plausible_size(const std::string& path, double declared_bytes, double file_bytes);

// Reads the first subimage of any format OIIO reads; 8/16-bit integer and
// half/float data keep their values (no normalisation). Throws IoError.
Image read_image(const std::string& path);

// Writes `img` converted to `type` (integers rounded and clamped to their
// range), atomically: a temporary file in the same folder renamed at the end.
// Float types need a format that holds them (EXR, TIFF). `.exr` is written
// with OpenEXR (zip; integer types as half scaled to 0..1, as OpenImageIO
// writes them), grey and RGB TIFF with libtiff (io/tiff_row_sink.h),
// everything else through OpenImageIO; `geo` is written as GeoTIFF tags
// into .tif/.tiff outputs. Throws IoError.
void write_image(const std::string& path, const Image& img, PixelType type, const GeoReference* geo = nullptr);

// True when the file name's format can store 32-bit float samples.
bool format_holds_float(const std::string& path);

}  // namespace lw
