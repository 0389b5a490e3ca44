#include "store/part_header.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "common/io_error.h"
#include "wavelet/balanced_scheme.h"
#include "wavelet/error.h"
#include "wavelet/filter_set.h"

namespace lw {
namespace {

struct CompressionName {
  const char* name;
  ExrCompression value;
};
const CompressionName kCompressions[] = {{"zip", ExrCompression::kZip},
                                         {"zips", ExrCompression::kZips},
                                         {"piz", ExrCompression::kPiz},
                                         {"none", ExrCompression::kNone}};

}  // namespace

GeoReference parse_header_georef(const std::string& text, const std::string& path) {
  try {
    return parse_georef(text);
  } catch (const std::invalid_argument& e) {
    throw IoError(path, std::string("invalid lenswave.georef: ") + e.what());
  }
}

void parse_header_names(const std::string& layout, const std::string& fit, const std::string& pixel_type,
                        PartHeader* h, const std::string& path) {
  try {
    h->layout = parse_layout(layout);
    h->fit = parse_fit(fit);
    h->pixel_type = parse_pixel_type(pixel_type);
  } catch (const std::exception& e) {
    throw IoError(path, std::string("bad store header: ") + e.what());
  }
}

void validate_part_header(const PartHeader& h, const std::string& path) {
  const long long limit = 1 << 20;  // a million samples a side: far beyond any real image
  if (h.original_width <= 0 || h.original_height <= 0 || h.padded_width <= 0 || h.padded_height <= 0 ||
      // --fit resample resizes to the nearest m * 2^L, which may be smaller.
      (h.fit == Fit::kPad && (h.original_width > h.padded_width || h.original_height > h.padded_height)) ||
      h.original_width > limit || h.original_height > limit || h.padded_width > limit ||
      h.padded_height > limit || h.levels < 0 || h.levels > 30 || (h.padded_width >> h.levels) <= 0 ||
      (h.padded_height >> h.levels) <= 0 || (h.padded_width % (1 << h.levels)) != 0 ||
      (h.padded_height % (1 << h.levels)) != 0)
    throw IoError(path, "impossible sizes or levels in the Lenswave header (" + std::to_string(h.padded_width) + "x" +
                            std::to_string(h.padded_height) + ", " + std::to_string(h.levels) + " levels)");
  if (h.tile_size < 8 || h.tile_size > 4096) throw IoError(path, "impossible tile size " + std::to_string(h.tile_size));
  if (h.slice < 0 || h.slice_count < 1 || h.slice >= h.slice_count)
    throw IoError(path, "invalid lenswave.slice / sliceCount");
  if (h.channels.empty() || h.channels.size() > 64) throw IoError(path, "no channels, or too many");
  try {
    find_filter_set(h.filter);
  } catch (const WaveletError&) {
    std::string shown;  // printable, so a damaged name does not vanish or garble the terminal
    for (unsigned char ch : h.filter.substr(0, 40)) {
      char buf[8];
      std::snprintf(buf, sizeof buf, ch >= 32 && ch < 127 ? "%c" : "\\x%02x", ch);
      shown += buf;
    }
    throw IoError(path, "the store's filter set '" + shown + "' is not one Lenswave knows (see 'lenswave filters')");
  }
}

const char* transform_kind_name(TransformKind t) { return t == TransformKind::kInteger ? "integer" : "float"; }

TransformKind parse_transform_kind(const std::string& s) {
  if (s == "integer") return TransformKind::kInteger;
  if (s == "float") return TransformKind::kFloat;
  throw std::invalid_argument("unknown transform '" + s + "' (integer, float)");
}

const char* store_codec_name(StoreCodec c) { return c == StoreCodec::kCompact ? "lw" : "exr"; }

StoreCodec parse_store_codec(const std::string& s) {
  if (s == "lw") return StoreCodec::kCompact;
  if (s == "exr") return StoreCodec::kExr;
  throw std::invalid_argument("unknown codec '" + s + "' (lw: the compact store, exr: float32 OpenEXR)");
}

const char* fit_name(Fit f) { return f == Fit::kResample ? "resample" : "pad"; }

Fit parse_fit(const std::string& s) {
  if (s == "pad") return Fit::kPad;
  if (s == "resample") return Fit::kResample;
  throw std::invalid_argument("unknown fit '" + s + "' (known: pad, resample)");
}

const char* exr_compression_name(ExrCompression c) {
  for (const CompressionName& n : kCompressions)
    if (n.value == c) return n.name;
  return "zip";
}

ExrCompression parse_exr_compression(const std::string& s) {
  for (const CompressionName& n : kCompressions)
    if (s == n.name) return n.value;
  throw std::invalid_argument("unknown compression '" + s + "' (zip, zips, piz, none)");
}

std::string storage_description(const PartHeader& h) {
  char buf[200];
  if (h.codec == StoreCodec::kCompact)
    std::snprintf(buf, sizeof buf, "%dx%d tiles, coefficient codec, %s coefficients, colour %s", h.tile_size,
                  h.tile_size, h.transform == TransformKind::kInteger ? "int32 (reversible integer transform)" : "float32",
                  color_transform_name(h.color));
  else
    std::snprintf(buf, sizeof buf, "%dx%d tiles, OpenEXR %s compression, float32", h.tile_size, h.tile_size,
                  exr_compression_name(h.compression));
  std::string out = buf;
  if (h.depthwise_levels > 0)
    out += ", depthwise " + std::to_string(h.depthwise_levels) + " levels of " + h.depthwise_filter + " over " +
           std::to_string(1 << h.depthwise_levels) + " slices" +
           (h.depthwise_context > 0 ? " in the level-" + std::to_string(h.depthwise_context) + " context" : "");
  return out;
}

const char* compression_label(const PartHeader& h) {
  return h.codec == StoreCodec::kCompact ? "lw" : exr_compression_name(h.compression);
}

const char* store_format_name(StoreCodec c) { return c == StoreCodec::kCompact ? "compact" : "OpenEXR"; }

LevelExtent original_extent(const PartHeader& h, int level) {
  if (h.fit == Fit::kPad)
    return {(h.original_width + (1 << level) - 1) >> level, (h.original_height + (1 << level) - 1) >> level};
  return {h.padded_width >> level, h.padded_height >> level};
}

LevelSampling level_sampling(const PartHeader& h, int level) {
  LevelSampling s;
  if (level <= 0) return s;  // level 0 is the input's own grid (also after --fit resample)
  // Centre of level-k sample i, in level-(k-1) sample indices: 2i + delta_k,
  // delta_k the centre of mass of that level's coarse filter. Composed:
  // centre of level-K sample i in level-0 indices = 2^K i + sum 2^(k-1) delta_k.
  const BalancedScheme& scheme = BalancedScheme::of(h.filter);
  const std::vector<double>& a = scheme.filters().a;
  double sum = 0, moment = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    sum += a[k];
    moment += a[k] * static_cast<double>(k);
  }
  double centre = 0;
  for (int k = 1; k <= level; ++k) {
    const double delta = scheme.level(k).a_origin + (sum != 0 ? moment / sum : 0.5 * (a.size() - 1.0));
    centre += std::ldexp(delta, k - 1);
  }
  const double step = std::ldexp(1.0, level);
  // Corner of the level-K sample: its centre (+0.5 for the corner convention) less half its size.
  const double offset = centre + 0.5 - 0.5 * step;
  const double rx = h.fit == Fit::kResample ? static_cast<double>(h.original_width) / h.padded_width : 1;
  const double ry = h.fit == Fit::kResample ? static_cast<double>(h.original_height) / h.padded_height : 1;
  s.scale_x = step * rx;
  s.scale_y = step * ry;
  s.offset_x = offset * rx;
  s.offset_y = offset * ry;
  return s;
}

}  // namespace lw
