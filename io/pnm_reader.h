// Binary and plain PGM/PPM files (P2, P3, P5, P6) read with Netpbm's own
// library (Debian libnetpbm) instead of OpenImageIO, whose start-up (~230 ms
// and ~130 MiB: libOpenImageIO loads ~260 shared libraries) is most of what
// a build from a PPM spends outside the transform. Taken for maxval 255
// (uint8) and 65535 (uint16), channels "Y" or "R", "G", "B": the samples as
// the file holds them. (Debian's OIIO 2.4 reads 16-bit PNM through float and
// gives some samples 1 too low, 47324 as 47323, so a store built from one
// was not exact.) Other maxvals (which OIIO rescales), PBM and PAM stay with
// OpenImageIO.
#pragma once
#include <memory>
#include <string>

#include "io/image_backend.h"

namespace lw {

// The reader for `path` when it is a PGM/PPM this reader takes (by its
// magic number and header, not its name); nullptr for every other file.
// Throws IoError naming `path` for a PGM/PPM whose header is broken.
std::unique_ptr<ImageFileReader> open_pnm_file(const std::string& path);

}  // namespace lw
