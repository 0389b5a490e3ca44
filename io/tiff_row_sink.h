// TIFF files written band by band with libtiff directly, without loading
// OpenImageIO (~230 ms and ~130 MiB at start-up): the file OIIO's writer
// makes (io/oiio_backend.cpp) in layout and samples — deflate with the
// horizontal predictor (floating-point predictor for floats), 32 rows per
// strip, interleaved samples, BigTIFF past ~3.5 GiB, GeoTIFF tags — with
// each whole strip compressed at once (libtiff then uses libdeflate), at
// deflate level 1 (OIIO: zlib's 6; ~10% larger files, a tenth of the time).
#pragma once
#include <memory>
#include <string>

#include "io/image_backend.h"

namespace lw {

// True when the direct writer makes the same image OIIO would: 1 channel
// (grey) or 3 (RGB), any PixelType but half. Other channel counts (alpha
// and extra samples) stay with OIIO.
bool tiff_row_sink_takes(const ImageFileWrite& image);

// Opens `file` for writing rows as `image` describes (image.pixels unused);
// `shown` names it in errors. Requires tiff_row_sink_takes(image). Throws
// IoError.
std::unique_ptr<ImageRowSink> create_tiff_row_sink(const std::string& file, const std::string& shown,
                                                   const ImageFileWrite& image);

}  // namespace lw
