// The Lenswave store: one OpenEXR file per dataset, one tiled part per slice
// (or time step), each part the balanced transform of that slice in the
// Figure-1 layout (see wavelet/plane.h), float32, ZIP by default. Every
// part's header says how to read it back:
//
//   lenswave.formatVersion  int     1
//   lenswave.filter         string  filter set ("short-quadratic", ...)
//   lenswave.levels         int     decomposition levels L
//   lenswave.layout         string  "balanced" | "standard" | "nonstandard"
//   lenswave.originalSize   v2i     input width, height
//   lenswave.paddedSize     v2i     transform width, height (= data window)
//   lenswave.fit            string  "pad" (edge repeat, cropped back) | "resample"
//   lenswave.pixelType      string  "uint8" | "uint16" | "int16" | "half" | "float"
//   lenswave.valueRange     v2f     min, max of the input slice (all channels)
//   lenswave.channels       string  channel names in the input's order ("R,G,B")
//   lenswave.slice          int     slice index in the dataset (0-based)
//   lenswave.sliceCount     int     slices in the whole dataset
//   lenswave.spacing        v3f     voxel size x, y, z (1,1,1 when unknown)
//   lenswave.source         string  the input file of this slice
//   lenswave.lossy          string  only in stores made by 'compress': what was dropped
//
// Parts are named "slice_NNNNN"; OpenEXR lists a part's channels
// alphabetically, lenswave.channels keeps their order.
#pragma once
#include <array>
#include <string>
#include <vector>

namespace lw {

constexpr int kStoreFormatVersion = 1;

struct PartHeader {
  int format_version = kStoreFormatVersion;
  std::string filter;
  int levels = 0;
  std::string layout = "balanced";
  int original_width = 0, original_height = 0;
  int padded_width = 0, padded_height = 0;
  std::string fit = "pad";
  std::string pixel_type = "float";
  float value_min = 0, value_max = 0;
  std::vector<std::string> channels;
  int slice = 0, slice_count = 1;
  std::array<float, 3> spacing = {1, 1, 1};
  std::string source;
  std::string lossy;  // empty: lossless
  int tile_size = 64;
  std::string compression = "zip";  // "zip" | "zips" | "piz" | "none"
};

// Compressions the store accepts, by OpenEXR's names.
bool known_compression(const std::string& name);

}  // namespace lw
