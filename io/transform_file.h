// A balanced transform in an OpenEXR file: one tiled part, one float32
// channel per image channel, the Figure-1 layout at the padded size, ZIP
// compression, and header attributes saying how to read it back:
//
//   lenswave.formatVersion  int     1
//   lenswave.filter         string  filter set name ("short-quadratic", ...)
//   lenswave.levels         int     decomposition levels L
//   lenswave.layout         string  "balanced" | "standard" | "nonstandard"
//   lenswave.originalSize   v2i     input width, height
//   lenswave.paddedSize     v2i     transform width, height (the data window)
//   lenswave.fit            string  "pad" (edge-replicate, cropped back) | "resample"
//   lenswave.pixelType      string  input type: "uint8" | "uint16" | "half" | "float"
//   lenswave.channels       string  channel names in the input's order, "R,G,B"
#pragma once
#include <string>
#include <vector>

namespace lw {

constexpr int kTransformFormatVersion = 1;

struct TransformHeader {
  int format_version = kTransformFormatVersion;
  std::string filter;
  int levels = 0;
  std::string layout = "balanced";
  int original_width = 0, original_height = 0;
  int padded_width = 0, padded_height = 0;
  std::string fit = "pad";
  std::string pixel_type = "float";
  std::vector<std::string> channels;
  int tile_size = 64;
};

struct TransformData {
  TransformHeader header;
  std::vector<float> planes;  // channel after channel, padded_width x padded_height each

  float* plane(int c) { return planes.data() + static_cast<size_t>(c) * header.padded_width * header.padded_height; }
  const float* plane(int c) const {
    return planes.data() + static_cast<size_t>(c) * header.padded_width * header.padded_height;
  }
};

// Atomic (temporary file renamed at the end). Throws IoError.
void write_transform(const std::string& path, const TransformData& t);
// Throws IoError for unreadable files, EXRs that are not Lenswave transforms,
// newer format versions and inconsistent headers.
TransformHeader read_transform_header(const std::string& path);
TransformData read_transform(const std::string& path);

}  // namespace lw
