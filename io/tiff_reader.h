// TIFF files read with libtiff directly (Debian libtiff-dev, which io/
// already links for io/tiff_row_sink.h) instead of OpenImageIO, whose
// start-up (~230 ms, ~260 shared libraries) every `build-task` of a TIFF
// input paid: at 64 tasks that start-up was most of the CPU the tasks spent
// beyond `build`'s (bench/column_blocks_cpu.py --tiff). Tiled files decode
// only the tiles a window of rows and columns touches, each once; striped
// files their rows' strips (the last strip decoded is kept, for bands that
// end inside one).
// Taken: one directory (no pages, no overviews), grey (MinIsBlack, 1
// sample) or RGB (3 samples, interleaved), no extra samples, not YCbCr or palette, 8-bit unsigned, 16-bit unsigned
// or signed, or 32-bit float samples, any compression libtiff decodes but
// old-style JPEG; channels "Y" or "R", "G", "B" and the samples as the file
// holds them, as OpenImageIO gives them. Everything else (pages, alpha,
// MinIsWhite, which OpenImageIO inverts, half, 1/4-bit, planar) stays with
// OpenImageIO.
#pragma once
#include <memory>
#include <string>

#include "io/image_backend.h"

namespace lw {

// The reader for `path` when it is a TIFF this reader takes (by its magic
// number and first directory, not its name); nullptr for every other file,
// a TIFF libtiff cannot open included (OpenImageIO then names the reason).
std::unique_ptr<ImageFileReader> open_tiff_file(const std::string& path);

}  // namespace lw
