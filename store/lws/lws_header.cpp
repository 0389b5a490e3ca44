#include "store/lws/lws_header.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <stdexcept>

#include "common/io_error.h"
#include "store/lws/container.h"
#include "wavelet/error.h"
#include "wavelet/filter_set.h"

namespace lw {
namespace {

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const std::string& s : v) out += (out.empty() ? "" : ",") + s;
  return out;
}

std::string numbers(std::initializer_list<double> v) {
  std::string out;
  char buf[40];
  for (double x : v) {
    std::snprintf(buf, sizeof buf, "%.17g", x);
    out += (out.empty() ? "" : " ") + std::string(buf);
  }
  return out;
}

class AttributeParser {
 public:
  AttributeParser(const std::map<std::string, std::string>& a, const std::string& path) : a_(a), path_(path) {}

  const std::string* find(const std::string& key) const {
    auto it = a_.find("lenswave." + key);
    return it == a_.end() ? nullptr : &it->second;
  }
  const std::string& text(const std::string& key) const {
    const std::string* v = find(key);
    if (!v) throw IoError(path_, "Lenswave store header lacks lenswave." + key);
    return *v;
  }
  // Exactly `count` whitespace-separated numbers, nothing else.
  std::vector<double> numbers(const std::string& key, size_t count) const {
    const std::string& s = text(key);
    std::vector<double> out;
    const char* p = s.c_str();
    while (*p) {
      while (*p == ' ') ++p;
      if (!*p) break;
      char* end = nullptr;
      const double v = std::strtod(p, &end);
      if (end == p || !std::isfinite(v)) bad(key);
      out.push_back(v);
      p = end;
    }
    if (out.size() != count) bad(key);
    return out;
  }
  int integer(const std::string& key) const {
    const double v = numbers(key, 1)[0];
    if (v != std::floor(v) || std::fabs(v) > 2147483647.0) bad(key);
    return static_cast<int>(v);
  }
  [[noreturn]] void bad(const std::string& key) const {
    throw IoError(path_, "bad value of lenswave." + key + " in the store header");
  }

 private:
  const std::map<std::string, std::string>& a_;
  const std::string& path_;
};

}  // namespace

std::map<std::string, std::string> to_attributes(const PartHeader& h) {
  std::map<std::string, std::string> a;
  a["lenswave.formatVersion"] =
      std::to_string(h.depthwise_levels > 0 ? kDepthwiseStoreFormatVersion : static_cast<int>(kContainerVersion));
  a["lenswave.filter"] = h.filter;
  a["lenswave.levels"] = std::to_string(h.levels);
  a["lenswave.layout"] = layout_name(h.layout);
  a["lenswave.originalSize"] = numbers({double(h.original_width), double(h.original_height)});
  a["lenswave.paddedSize"] = numbers({double(h.padded_width), double(h.padded_height)});
  a["lenswave.fit"] = fit_name(h.fit);
  a["lenswave.pixelType"] = pixel_type_name(h.pixel_type);
  a["lenswave.valueRange"] = numbers({h.value_min, h.value_max});
  a["lenswave.channels"] = join(h.channels);
  a["lenswave.slice"] = std::to_string(h.slice);
  a["lenswave.sliceCount"] = std::to_string(h.slice_count);
  a["lenswave.spacing"] = numbers({h.spacing[0], h.spacing[1], h.spacing[2]});
  a["lenswave.source"] = h.source;
  if (!h.lossy.empty()) a["lenswave.lossy"] = h.lossy;
  if (h.geo.valid) a["lenswave.georef"] = format_georef(h.geo);
  a["lenswave.tileSize"] = std::to_string(h.tile_size);
  a["lenswave.transform"] = transform_kind_name(h.transform);
  a["lenswave.color"] = color_transform_name(h.color);
  if (h.transform == TransformKind::kInteger) a["lenswave.detailGain"] = numbers({h.detail_gain[0], h.detail_gain[1]});
  if (h.depthwise_levels > 0) {
    a["lenswave.depthwiseLevels"] = std::to_string(h.depthwise_levels);
    a["lenswave.depthwiseFilter"] = h.depthwise_filter;
    a["lenswave.depthwiseContext"] = std::to_string(h.depthwise_context);
  }
  return a;
}

PartHeader from_attributes(const std::map<std::string, std::string>& attributes, const std::string& path) {
  const AttributeParser a(attributes, path);
  if (!a.find("formatVersion"))
    throw IoError(path, "not a Lenswave store (no lenswave.formatVersion attribute); build one with 'lenswave build'");
  PartHeader h;
  h.codec = StoreCodec::kCompact;
  h.format_version = a.integer("formatVersion");
  // The compact store's format is its container's: 2 (read only) or 3
  // (written now; store/lws/container.h); 4 is 3's container holding a
  // depthwise transform.
  if (h.format_version > kDepthwiseStoreFormatVersion)
    throw IoError(path, "made by a newer Lenswave (store format " + std::to_string(h.format_version) +
                            "; this one reads up to " + std::to_string(kDepthwiseStoreFormatVersion) + ")");
  if (h.format_version < kCompactStoreFormatVersion)
    throw IoError(path, "invalid lenswave.formatVersion " + std::to_string(h.format_version));
  h.filter = a.text("filter");
  if (h.filter.empty() || h.filter.find('\0') != std::string::npos) a.bad("filter");
  h.levels = a.integer("levels");
  const std::string& layout = a.text("layout");
  const std::vector<double> o = a.numbers("originalSize", 2), p = a.numbers("paddedSize", 2);
  for (double v : {o[0], o[1], p[0], p[1]})
    if (v != std::floor(v) || v < 0 || v > 2147483647.0) a.bad("originalSize / paddedSize");
  h.original_width = static_cast<int>(o[0]);
  h.original_height = static_cast<int>(o[1]);
  h.padded_width = static_cast<int>(p[0]);
  h.padded_height = static_cast<int>(p[1]);
  parse_header_names(layout, a.text("fit"), a.text("pixelType"), &h, path);
  const std::vector<double> r = a.numbers("valueRange", 2);
  h.value_min = static_cast<float>(r[0]);
  h.value_max = static_cast<float>(r[1]);
  const std::string& order = a.text("channels");
  for (size_t start = 0; start <= order.size();) {
    const size_t comma = std::min(order.find(',', start), order.size());
    h.channels.push_back(order.substr(start, comma - start));
    start = comma + 1;
  }
  for (const std::string& c : h.channels)
    if (c.empty()) a.bad("channels");
  h.slice = a.integer("slice");
  h.slice_count = a.integer("sliceCount");
  const std::vector<double> sp = a.numbers("spacing", 3);
  h.spacing = {static_cast<float>(sp[0]), static_cast<float>(sp[1]), static_cast<float>(sp[2])};
  if (const std::string* s = a.find("source")) h.source = *s;
  if (const std::string* s = a.find("lossy")) h.lossy = *s;
  if (const std::string* s = a.find("georef")) h.geo = parse_header_georef(*s, path);
  h.tile_size = a.integer("tileSize");
  const std::string& t = a.text("transform");
  if (t == "integer") h.transform = TransformKind::kInteger;
  else if (t == "float") h.transform = TransformKind::kFloat;
  else a.bad("transform");
  try {
    h.color = parse_color_transform(a.text("color"));
  } catch (const std::invalid_argument&) {
    a.bad("color");
  }
  if (h.color != ColorTransform::kNone && (h.channels.size() < 3 || h.transform != TransformKind::kInteger)) a.bad("color");
  if (h.transform == TransformKind::kInteger) {
    const std::vector<double> g = a.numbers("detailGain", 2);
    h.detail_gain = {g[0], g[1]};
  }
  if (h.format_version == kDepthwiseStoreFormatVersion) {
    h.depthwise_levels = a.integer("depthwiseLevels");
    h.depthwise_filter = a.text("depthwiseFilter");
    h.depthwise_context = a.integer("depthwiseContext");
    if (h.depthwise_context < 0 || h.depthwise_context > h.levels) a.bad("depthwiseContext");
    if (h.depthwise_levels < 1 || h.depthwise_levels > 16) a.bad("depthwiseLevels");
    if (h.transform != TransformKind::kInteger) a.bad("transform");
    try {
      find_filter_set(h.depthwise_filter);
    } catch (const WaveletError&) {
      a.bad("depthwiseFilter");
    }
  } else if (a.find("depthwiseLevels")) {
    a.bad("formatVersion");
  }
  validate_part_header(h, path);
  return h;
}

}  // namespace lw
