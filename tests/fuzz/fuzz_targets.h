// The fuzz targets: one function per reader, each taking the raw bytes of
// one input file. The same functions back the libFuzzer programs (clang,
// tools/fuzz.sh) and the regression test that replays every corpus and
// regressions/ file in the ordinary gcc builds
// (fuzz_regression_test.cpp), so every crash found stays a test.
//
// Contract of each target: the bytes are handed to the real reader the CLI
// uses; a refusal the reader is meant to give (lw::IoError, WaveletError,
// CodecError, std::invalid_argument from the core) is caught and is fine;
// anything else (a crash, a sanitizer report, any other exception such as
// std::bad_alloc or std::out_of_range) is a finding. Always returns 0.
#pragma once
#include <cstddef>
#include <cstdint>

namespace lw::fuzz {

// A store of either format (1: multi-part tiled OpenEXR; 2: the compact
// .lws container) through StoreReader: every header, then the coarse image,
// the full image and one query window of each slice, as info, reconstruct
// and roi do.
int fuzz_store(const uint8_t* data, size_t size);

// An integer tile blob of the compact store's codec (the first three bytes:
// width, height and rows wanted, each modulo 64, plus 1) through
// decode_int_tile and decode_int_tile_rows: the cut decode must match the
// whole one's rows and write nothing else.
int fuzz_codec(const uint8_t* data, size_t size);

// An image (PNG, TIFF, EXR, NIfTI, ... by content) through the build's
// input path: open_slices, every row of every slice, and read_image.
int fuzz_image(const uint8_t* data, size_t size);

// Contour text, or JSON when it starts with '{' or '[', through read_contours.
int fuzz_contours(const uint8_t* data, size_t size);

// A curve, SVG when it holds a '<', else "x y" text, through read_curve.
int fuzz_curve(const uint8_t* data, size_t size);

}  // namespace lw::fuzz
