// The header model of every Lenswave store: one part per slice (or time
// step), each part the balanced transform of that slice in the Figure-1
// layout (see wavelet/plane.h), tiled. Format 1 is float32 OpenEXR (ZIP by
// default; store/exr/), and every part's header says how to read it back:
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
//   lenswave.georef         string  only for GeoTIFF inputs: level-0 georeferencing
//                                   (common/georef.h, format_georef)
//
// Parts are named "slice_NNNNN"; OpenEXR lists a part's channels
// alphabetically, lenswave.channels keeps their order.
//
// Format 2, the compact store (store/lws/, container in
// store/lws/container.h): the same attributes as text, plus
//
//   lenswave.transform      "integer" (reversible lifting, int32 coefficients)
//                           | "float" (the float transform, float32 coefficients)
//   lenswave.color          "rct" | "ycocg-r" | "none": colour transform of the
//                           first three channels before the wavelet transform
//   lenswave.tileSize       tile width and height
//   lenswave.detailGain     integer transform: the detail bands' gain at odd and
//                           even levels (float detail = gain x stored detail, in
//                           the interior); the coarse band has gain 1
//
// and each tile of each channel is coded by codec/coefficient_codec.h.
//
// Format 4 (the same container as 3; only `build --depthwise` writes it, so
// that readers before it refuse such a store by its format number) adds
//
//   lenswave.depthwiseLevels  levels L of the integer transform along z over
//                             groups of 2^L slices (wavelet/depthwise_lifting.h)
//   lenswave.depthwiseFilter  its filter set
//   lenswave.depthwiseContext level D: the z transform covers the 2D
//                             coefficients of the level-D context, the
//                             top-left (W >> D) x (H >> D) (0: all of them)
//
// and then part p's tiles hold position p of its group's z-transform of the
// slices' 2D coefficients; StoreReader hands out the slices' coefficients
// all the same (store/lws/depthwise_tiles.h). The other attributes of part p
// are slice p's.
#pragma once
#include <array>
#include <map>
#include <string>
#include <vector>

#include "common/georef.h"
#include "common/image.h"
#include "wavelet/color_transform.h"
#include "wavelet/layouts.h"

namespace lw {

constexpr int kStoreFormatVersion = 1;         // the float32 OpenEXR store
constexpr int kCompactStoreFormatVersion = 2;  // the compact store
constexpr int kDepthwiseStoreFormatVersion = 4;  // a compact store transformed along z too

// What the coefficients are: float32 of the filter bank, or int32 of its
// reversible lifting form.
enum class TransformKind { kFloat, kInteger };
const char* transform_kind_name(TransformKind t);        // "float", "integer"
TransformKind parse_transform_kind(const std::string& s);  // throws std::invalid_argument

// How the input was brought to m * 2^L: lossless edge padding, or resizing.
enum class Fit { kPad, kResample };
const char* fit_name(Fit f);            // "pad", "resample"
Fit parse_fit(const std::string& s);    // throws std::invalid_argument

// OpenEXR stores' compression.
enum class ExrCompression { kZip, kZips, kPiz, kNone };
const char* exr_compression_name(ExrCompression c);          // "zip", "zips", "piz", "none"
ExrCompression parse_exr_compression(const std::string& s);  // throws std::invalid_argument

// Which file a store is: OpenEXR (format 1) or the compact container (format 2).
enum class StoreCodec { kExr, kCompact };
const char* store_codec_name(StoreCodec c);        // "exr", "lw"
StoreCodec parse_store_codec(const std::string& s);  // throws std::invalid_argument

struct PartHeader {
  int format_version = kStoreFormatVersion;
  std::string filter;
  int levels = 0;
  Layout layout = Layout::kBalanced;
  int original_width = 0, original_height = 0;
  int padded_width = 0, padded_height = 0;
  Fit fit = Fit::kPad;
  PixelType pixel_type = PixelType::kFloat;
  float value_min = 0, value_max = 0;
  std::vector<std::string> channels;
  int slice = 0, slice_count = 1;
  std::array<float, 3> spacing = {1, 1, 1};
  std::string source;
  std::string lossy;  // empty: lossless
  int tile_size = 64;
  ExrCompression compression = ExrCompression::kZip;  // OpenEXR stores
  StoreCodec codec = StoreCodec::kExr;
  TransformKind transform = TransformKind::kFloat;
  ColorTransform color = ColorTransform::kNone;
  std::array<double, 2> detail_gain = {1, 1};  // integer transform: odd, even levels
  GeoReference geo;  // lenswave.georef (common/georef.h's text form); GeoTIFF inputs only
  int depthwise_levels = 0;     // format 4: levels along z (0: every part is its slice's)
  std::string depthwise_filter;  // format 4: their filter set
  int depthwise_context = 0;     // format 4: the region transformed along z, a context level
};

// How a part's tiles are stored, as `info` says it: "64x64 tiles, coefficient
// codec, float32 coefficients, colour none" or "64x64 tiles, OpenEXR zip
// compression, float32".
std::string storage_description(const PartHeader& h);
// The compression `info --json` names: "lw" (the coefficient codec) or
// OpenEXR's ("zip", "piz", ...).
const char* compression_label(const PartHeader& h);
// "compact" or "OpenEXR", for messages.
const char* store_format_name(StoreCodec c);

// Checks sizes and levels that every store must satisfy (both formats).
void validate_part_header(const PartHeader& h, const std::string& path);

// Header values are parsed once, when a store is opened: every string of
// the file is checked there, and code compares enums.

// For the format backends (store/exr, store/lws): the named values of a
// header (layout, fit, pixel type) and its georeferencing text, parsed, or
// IoError naming `path`.
void parse_header_names(const std::string& layout, const std::string& fit, const std::string& pixel_type,
                        PartHeader* h, const std::string& path);
GeoReference parse_header_georef(const std::string& text, const std::string& path);

// The sampling of level K of a store: 2^K level-0 samples per level-K sample
// (padded builds; original/padded times that for --fit resample), shifted by
// the phase of the filter set's coarse filter at each level (the centre of
// mass of `a` from its origin, which alternates with the odd end): 0 for
// the even-length sets, whose level-K sample covers the 2^K x 2^K block it
// starts; bior2.2 at levels 1, 2, 3: +0.5, -0.5, +1.5. Level 0 is the
// identity.
LevelSampling level_sampling(const PartHeader& h, int level);

// The samples of level `level` that cover the original image, which is what
// the level is cropped to when shown or written: of a padded build the
// top-left ceil(original / 2^level) (the rest repeats the edge), of a
// resampled one the whole padded level (padded >> level). Here, with the
// header, since it is a fact of the part's geometry, like level_sampling;
// the pipeline and the viewer both crop by it.
struct LevelExtent {
  int width = 0, height = 0;
};
LevelExtent original_extent(const PartHeader& h, int level);

}  // namespace lw
