#include <ImfChannelList.h>
#include <ImfCompression.h>
#include <ImfFloatAttribute.h>
#include <ImfIntAttribute.h>
#include <ImfPartType.h>
#include <ImfStringAttribute.h>
#include <ImfTileDescription.h>
#include <ImfVecAttribute.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <stdexcept>

#include "io/io_error.h"
#include "io/store_exr.h"
#include "wavelet/error.h"
#include "wavelet/filter_set.h"

namespace lw {
namespace {

GeoReference georef_of(const std::string& text, const std::string& path) {
  try {
    return parse_georef(text);
  } catch (const std::invalid_argument& e) {
    throw IoError(path, std::string("invalid lenswave.georef: ") + e.what());
  }
}

const char* kVersion = "lenswave.formatVersion";

struct CompressionName {
  const char* name;
  Imf::Compression value;
  ExrCompression ours;
};
const CompressionName kCompressions[] = {{"zip", Imf::ZIP_COMPRESSION, ExrCompression::kZip},
                                         {"zips", Imf::ZIPS_COMPRESSION, ExrCompression::kZips},
                                         {"piz", Imf::PIZ_COMPRESSION, ExrCompression::kPiz},
                                         {"none", Imf::NO_COMPRESSION, ExrCompression::kNone}};

// The header's named values, checked once here.
void parse_enums(const std::string& layout, const std::string& fit, const std::string& pixel_type, PartHeader* h,
                 const std::string& path) {
  try {
    h->layout = parse_layout(layout);
    h->fit = parse_fit(fit);
    h->pixel_type = parse_pixel_type(pixel_type);
  } catch (const std::exception& e) {
    throw IoError(path, std::string("bad store header: ") + e.what());
  }
}

template <class A>
const A& need(const Imf::Header& h, const std::string& path, const char* name) {
  const A* a = h.findTypedAttribute<A>(name);
  if (!a) throw IoError(path, std::string("Lenswave store header lacks ") + name);
  return *a;
}

std::string part_name(int slice) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "slice_%05d", slice);
  return buf;
}

}  // namespace

void validate_part_header(const PartHeader& h, const std::string& path) {
  const long long limit = 1 << 20;  // a million samples a side: far beyond any real image
  if (h.original_width <= 0 || h.original_height <= 0 || h.padded_width <= 0 || h.padded_height <= 0 ||
      h.original_width > h.padded_width || h.original_height > h.padded_height || h.padded_width > limit ||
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
const char* store_codec_name(StoreCodec c) { return c == StoreCodec::kCompact ? "lw" : "exr"; }

const char* fit_name(Fit f) { return f == Fit::kResample ? "resample" : "pad"; }

Fit parse_fit(const std::string& s) {
  if (s == "pad") return Fit::kPad;
  if (s == "resample") return Fit::kResample;
  throw std::invalid_argument("unknown fit '" + s + "' (known: pad, resample)");
}

const char* exr_compression_name(ExrCompression c) {
  for (const CompressionName& n : kCompressions)
    if (n.ours == c) return n.name;
  return "zip";
}

ExrCompression parse_exr_compression(const std::string& s) {
  for (const CompressionName& n : kCompressions)
    if (s == n.name) return n.ours;
  throw std::invalid_argument("unknown compression '" + s + "' (zip, zips, piz, none)");
}

bool known_compression(const std::string& name) {
  for (const CompressionName& c : kCompressions)
    if (name == c.name) return true;
  return false;
}

Imf::Header to_exr_header(const PartHeader& h) {
  Imf::Header hdr(h.padded_width, h.padded_height);
  hdr.compression() = Imf::ZIP_COMPRESSION;
  for (const CompressionName& c : kCompressions)
    if (h.compression == c.ours) hdr.compression() = c.value;
  hdr.setTileDescription(Imf::TileDescription(h.tile_size, h.tile_size, Imf::ONE_LEVEL));
  hdr.lineOrder() = Imf::RANDOM_Y;  // tiles go out in the order they finish
  hdr.setName(part_name(h.slice));
  hdr.setType(Imf::TILEDIMAGE);
  for (const std::string& c : h.channels) hdr.channels().insert(c, Imf::Channel(Imf::FLOAT));
  hdr.insert(kVersion, Imf::IntAttribute(h.format_version));
  hdr.insert("lenswave.filter", Imf::StringAttribute(h.filter));
  hdr.insert("lenswave.levels", Imf::IntAttribute(h.levels));
  // Repeats the tile description so that a damaged one is caught: OpenEXR
  // decodes a tile of the wrong declared size into wrong pixels or worse.
  hdr.insert("lenswave.tileSize", Imf::IntAttribute(h.tile_size));
  hdr.insert("lenswave.layout", Imf::StringAttribute(layout_name(h.layout)));
  hdr.insert("lenswave.originalSize", Imf::V2iAttribute(Imath::V2i(h.original_width, h.original_height)));
  hdr.insert("lenswave.paddedSize", Imf::V2iAttribute(Imath::V2i(h.padded_width, h.padded_height)));
  hdr.insert("lenswave.fit", Imf::StringAttribute(fit_name(h.fit)));
  hdr.insert("lenswave.pixelType", Imf::StringAttribute(pixel_type_name(h.pixel_type)));
  hdr.insert("lenswave.valueRange", Imf::V2fAttribute(Imath::V2f(h.value_min, h.value_max)));
  std::string order;
  for (const std::string& c : h.channels) order += (order.empty() ? "" : ",") + c;
  hdr.insert("lenswave.channels", Imf::StringAttribute(order));
  hdr.insert("lenswave.slice", Imf::IntAttribute(h.slice));
  hdr.insert("lenswave.sliceCount", Imf::IntAttribute(h.slice_count));
  hdr.insert("lenswave.spacing", Imf::V3fAttribute(Imath::V3f(h.spacing[0], h.spacing[1], h.spacing[2])));
  hdr.insert("lenswave.source", Imf::StringAttribute(h.source));
  if (!h.lossy.empty()) hdr.insert("lenswave.lossy", Imf::StringAttribute(h.lossy));
  if (h.geo.valid) hdr.insert("lenswave.georef", Imf::StringAttribute(format_georef(h.geo)));
  return hdr;
}

PartHeader from_exr_header(const Imf::Header& hdr, const std::string& path) {
  if (!hdr.findTypedAttribute<Imf::IntAttribute>(kVersion))
    throw NotAStoreError(path, "not a Lenswave store (no lenswave.formatVersion attribute); build one with 'lenswave build'");
  PartHeader h;
  h.format_version = need<Imf::IntAttribute>(hdr, path, kVersion).value();
  if (h.format_version > kStoreFormatVersion)
    throw IoError(path, "made by a newer Lenswave (store format " + std::to_string(h.format_version) +
                            "; this one reads up to " + std::to_string(kStoreFormatVersion) + ")");
  if (h.format_version < 1) throw IoError(path, "invalid lenswave.formatVersion " + std::to_string(h.format_version));
  h.filter = need<Imf::StringAttribute>(hdr, path, "lenswave.filter").value();
  h.levels = need<Imf::IntAttribute>(hdr, path, "lenswave.levels").value();
  const std::string layout = need<Imf::StringAttribute>(hdr, path, "lenswave.layout").value();
  const Imath::V2i o = need<Imf::V2iAttribute>(hdr, path, "lenswave.originalSize").value();
  const Imath::V2i p = need<Imf::V2iAttribute>(hdr, path, "lenswave.paddedSize").value();
  h.original_width = o.x;
  h.original_height = o.y;
  h.padded_width = p.x;
  h.padded_height = p.y;
  const std::string fit = need<Imf::StringAttribute>(hdr, path, "lenswave.fit").value();
  const std::string pixel_type = need<Imf::StringAttribute>(hdr, path, "lenswave.pixelType").value();
  parse_enums(layout, fit, pixel_type, &h, path);
  if (const auto* r = hdr.findTypedAttribute<Imf::V2fAttribute>("lenswave.valueRange")) {
    h.value_min = r->value().x;
    h.value_max = r->value().y;
  }
  if (const auto* a = hdr.findTypedAttribute<Imf::IntAttribute>("lenswave.slice")) h.slice = a->value();
  if (const auto* a = hdr.findTypedAttribute<Imf::IntAttribute>("lenswave.sliceCount")) h.slice_count = a->value();
  if (const auto* a = hdr.findTypedAttribute<Imf::V3fAttribute>("lenswave.spacing"))
    h.spacing = {a->value().x, a->value().y, a->value().z};
  if (const auto* a = hdr.findTypedAttribute<Imf::StringAttribute>("lenswave.source")) h.source = a->value();
  if (const auto* a = hdr.findTypedAttribute<Imf::StringAttribute>("lenswave.lossy")) h.lossy = a->value();
  if (const auto* a = hdr.findTypedAttribute<Imf::StringAttribute>("lenswave.georef")) h.geo = georef_of(a->value(), path);

  const Imath::Box2i dw = hdr.dataWindow();
  if (dw.min.x != 0 || dw.min.y != 0 || dw.max.x + 1 != h.padded_width || dw.max.y + 1 != h.padded_height)
    throw IoError(path, "data window does not match lenswave.paddedSize");
  if (!hdr.hasTileDescription()) throw IoError(path, "store parts must be tiled");
  h.tile_size = static_cast<int>(hdr.tileDescription().xSize);
  if (hdr.tileDescription().xSize != hdr.tileDescription().ySize || h.tile_size < 8 || h.tile_size > 4096 ||
      hdr.tileDescription().mode != Imf::ONE_LEVEL)
    throw IoError(path, "the store's tiles are not square single-level tiles of 8..4096 samples");
  if (const auto* a = hdr.findTypedAttribute<Imf::IntAttribute>("lenswave.tileSize"))
    if (a->value() != h.tile_size)
      throw IoError(path, "the tile description (" + std::to_string(h.tile_size) + ") disagrees with lenswave.tileSize (" +
                              std::to_string(a->value()) + "): the header is damaged");
  bool known = false;
  for (const CompressionName& c : kCompressions)
    if (hdr.compression() == c.value) h.compression = c.ours, known = true;
  if (!known) throw IoError(path, "the store's OpenEXR compression is not one Lenswave writes (zip, zips, piz, none)");

  std::vector<std::string> stored;
  for (auto it = hdr.channels().begin(); it != hdr.channels().end(); ++it) {
    if (it.channel().type != Imf::FLOAT) throw IoError(path, "store channels must be float32");
    stored.push_back(it.name());
  }
  if (stored.empty()) throw IoError(path, "no channels");
  const std::string order = need<Imf::StringAttribute>(hdr, path, "lenswave.channels").value();
  for (size_t start = 0; start <= order.size();) {
    const size_t comma = std::min(order.find(',', start), order.size());
    h.channels.push_back(order.substr(start, comma - start));
    start = comma + 1;
  }
  std::vector<std::string> a = stored, b = h.channels;
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  if (a != b) throw IoError(path, "lenswave.channels does not match the file's channels");
  validate_part_header(h, path);
  return h;
}

}  // namespace lw

// --- format 2: the header as text attributes ---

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
  a["lenswave.formatVersion"] = std::to_string(kCompactStoreFormatVersion);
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
  return a;
}

PartHeader from_attributes(const std::map<std::string, std::string>& attributes, const std::string& path) {
  const AttributeParser a(attributes, path);
  if (!a.find("formatVersion"))
    throw IoError(path, "not a Lenswave store (no lenswave.formatVersion attribute); build one with 'lenswave build'");
  PartHeader h;
  h.codec = StoreCodec::kCompact;
  h.format_version = a.integer("formatVersion");
  if (h.format_version > kCompactStoreFormatVersion)
    throw IoError(path, "made by a newer Lenswave (store format " + std::to_string(h.format_version) +
                            "; this one reads up to " + std::to_string(kCompactStoreFormatVersion) + ")");
  if (h.format_version != kCompactStoreFormatVersion)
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
  parse_enums(layout, a.text("fit"), a.text("pixelType"), &h, path);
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
  if (const std::string* s = a.find("georef")) h.geo = georef_of(*s, path);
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
  validate_part_header(h, path);
  return h;
}

}  // namespace lw
