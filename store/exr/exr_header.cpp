#include "store/exr/exr_header.h"

#include <ImfChannelList.h>
#include <ImfCompression.h>
#include <ImfFloatAttribute.h>
#include <ImfIntAttribute.h>
#include <ImfPartType.h>
#include <ImfStringAttribute.h>
#include <ImfTileDescription.h>
#include <ImfVecAttribute.h>

#include <algorithm>
#include <cstdio>

#include "common/io_error.h"

namespace lw {
namespace {

const char* kVersion = "lenswave.formatVersion";

// ExrCompression <-> OpenEXR's compressions.
struct CompressionName {
  Imf::Compression value;
  ExrCompression ours;
};
const CompressionName kCompressions[] = {{Imf::ZIP_COMPRESSION, ExrCompression::kZip},
                                         {Imf::ZIPS_COMPRESSION, ExrCompression::kZips},
                                         {Imf::PIZ_COMPRESSION, ExrCompression::kPiz},
                                         {Imf::NO_COMPRESSION, ExrCompression::kNone}};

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
  parse_header_names(layout, fit, pixel_type, &h, path);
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
  if (const auto* a = hdr.findTypedAttribute<Imf::StringAttribute>("lenswave.georef")) h.geo = parse_header_georef(a->value(), path);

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
