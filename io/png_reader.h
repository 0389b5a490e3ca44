// 8- and 16-bit grey and RGB PNG files read with libpng directly (Debian
// libpng-dev) instead of OpenImageIO, whose start-up (~230 ms and ~140 MiB)
// was most of what a build from a PNG spent outside the transform, as
// io/pnm_reader.h does for PGM/PPM. libpng lives in the small module
// liblenswave_png.so (io/png_module.cpp), loaded on the first PNG: linked
// into the program, libpng would sit in the process's global scope ahead of
// liblenswave_oiio.so's quiet wrappers (io/quiet_png.cpp), and OpenImageIO's
// own PNG reads and writes would print libpng's messages again.
// Taken: bit depth 8 or 16, colour type grey or RGB, not interlaced, no
// tRNS chunk; the samples as the file holds them, channels "Y" or "R", "G",
// "B", as OpenImageIO gives them. Palette, 1/2/4-bit, interlaced files and
// those with alpha (which OpenImageIO associates) stay with OpenImageIO.
#pragma once
#include <memory>
#include <string>

#include "io/image_backend.h"

namespace lw {

// The reader for `path` when it is a PNG this reader takes (by its
// signature and header, not its name); nullptr for every other file.
// Throws IoError naming `path` for a PNG whose header is broken, or when
// the module cannot be loaded.
std::unique_ptr<ImageFileReader> open_png_file(const std::string& path);

// What liblenswave_png.so exports (its entry point returns one).
class PngOpener {
 public:
  virtual ~PngOpener() = default;
  // As open_png_file, for a file that starts with PNG's signature.
  virtual std::unique_ptr<ImageFileReader> open(const std::string& path) const = 0;
};

}  // namespace lw

// The module's one exported symbol.
extern "C" const lw::PngOpener* lenswave_png_opener();
