// Image files in and out, through OpenImageIO (every format it reads).
#pragma once
#include <string>

#include "io/image.h"

namespace lw {

// Reads the first subimage of any format OIIO reads; 8/16-bit integer and
// half/float data keep their values (no normalisation). Throws IoError.
Image read_image(const std::string& path);

// Writes `img` converted to `type` (integers rounded and clamped to their
// range), atomically: a temporary file in the same folder renamed at the end.
// Float types need a format that holds them (EXR, TIFF). Throws IoError.
void write_image(const std::string& path, const Image& img, PixelType type);

// True when the file name's format can store 32-bit float samples.
bool format_holds_float(const std::string& path);

}  // namespace lw
