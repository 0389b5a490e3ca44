// The GeoTIFF tags (OGC GeoTIFF 1.1: ModelPixelScale 33550, ModelTiepoint
// 33922, ModelTransformation 34264, GeoKeyDirectory 34735, GeoDoubleParams
// 34736, GeoAsciiParams 34737) read and written with libtiff, since
// Debian's OpenImageIO neither reports nor writes them. Part of
// liblenswave_oiio.so.
#pragma once
#include <string>

#include "common/georef.h"

namespace lw {

// The first directory's georeferencing; invalid when the file has no
// tie point/scale or transformation (or is not a TIFF). PixelIsPoint files
// come back in the PixelIsArea convention of GeoReference.
GeoReference read_geotiff_tags(const std::string& path);

// Adds the tags to the TIFF `file` (already written); `shown` names it in
// errors. Throws IoError.
void write_geotiff_tags(const std::string& file, const std::string& shown, const GeoReference& g);

// The GeoKey's name for an id ("GeoKey<id>" when it has no name here).
std::string geokey_name(int id);

}  // namespace lw
