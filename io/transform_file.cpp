#include "io/transform_file.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfStringAttribute.h>
#include <ImfTiledOutputFile.h>
#include <ImfVecAttribute.h>
#include <ImfCompression.h>
#include <ImfTileDescription.h>

#include <algorithm>
#include <exception>

#include "io/atomic_file.h"
#include "io/io_error.h"

namespace lw {
namespace {

const char* kVersion = "lenswave.formatVersion";

void set_string(Imf::Header& h, const char* name, const std::string& v) {
  h.insert(name, Imf::StringAttribute(v));
}

template <class A>
const A& need(const Imf::Header& h, const std::string& path, const char* name) {
  const A* a = h.findTypedAttribute<A>(name);
  if (!a) throw IoError(path, std::string("Lenswave transform header lacks ") + name);
  return *a;
}

}  // namespace

void write_transform(const std::string& path, const TransformData& t) {
  const TransformHeader& th = t.header;
  const int w = th.padded_width, h = th.padded_height;
  AtomicFile file(path);
  try {
    Imf::Header hdr(w, h);
    hdr.compression() = Imf::ZIP_COMPRESSION;
    hdr.setTileDescription(Imf::TileDescription(th.tile_size, th.tile_size, Imf::ONE_LEVEL));
    for (const std::string& c : th.channels) hdr.channels().insert(c, Imf::Channel(Imf::FLOAT));
    hdr.insert(kVersion, Imf::IntAttribute(th.format_version));
    set_string(hdr, "lenswave.filter", th.filter);
    hdr.insert("lenswave.levels", Imf::IntAttribute(th.levels));
    set_string(hdr, "lenswave.layout", th.layout);
    hdr.insert("lenswave.originalSize", Imf::V2iAttribute(Imath::V2i(th.original_width, th.original_height)));
    hdr.insert("lenswave.paddedSize", Imf::V2iAttribute(Imath::V2i(w, h)));
    set_string(hdr, "lenswave.fit", th.fit);
    set_string(hdr, "lenswave.pixelType", th.pixel_type);
    std::string order;
    for (const std::string& c : th.channels) order += (order.empty() ? "" : ",") + c;
    set_string(hdr, "lenswave.channels", order);
    Imf::TiledOutputFile out(file.temp_path().c_str(), hdr);
    Imf::FrameBuffer fb;
    for (size_t c = 0; c < th.channels.size(); ++c)
      fb.insert(th.channels[c], Imf::Slice(Imf::FLOAT, (char*)t.plane(static_cast<int>(c)), sizeof(float),
                                           sizeof(float) * static_cast<size_t>(w)));
    out.setFrameBuffer(fb);
    out.writeTiles(0, out.numXTiles() - 1, 0, out.numYTiles() - 1);
  } catch (const IoError&) {
    throw;
  } catch (const std::exception& e) {
    throw IoError(path, std::string("cannot write OpenEXR: ") + e.what());
  }
  file.commit();
}

namespace {

TransformHeader parse_header(const Imf::Header& hdr, const std::string& path) {
  if (!hdr.findTypedAttribute<Imf::IntAttribute>(kVersion))
    throw IoError(path, "not a Lenswave transform (no lenswave.formatVersion attribute); build one with 'lenswave build'");
  TransformHeader th;
  th.format_version = need<Imf::IntAttribute>(hdr, path, kVersion).value();
  if (th.format_version > kTransformFormatVersion)
    throw IoError(path, "made by a newer Lenswave (format version " + std::to_string(th.format_version) +
                            ", this one reads up to " + std::to_string(kTransformFormatVersion) + ")");
  th.filter = need<Imf::StringAttribute>(hdr, path, "lenswave.filter").value();
  th.levels = need<Imf::IntAttribute>(hdr, path, "lenswave.levels").value();
  th.layout = need<Imf::StringAttribute>(hdr, path, "lenswave.layout").value();
  const Imath::V2i o = need<Imf::V2iAttribute>(hdr, path, "lenswave.originalSize").value();
  const Imath::V2i p = need<Imf::V2iAttribute>(hdr, path, "lenswave.paddedSize").value();
  th.original_width = o.x;
  th.original_height = o.y;
  th.padded_width = p.x;
  th.padded_height = p.y;
  th.fit = need<Imf::StringAttribute>(hdr, path, "lenswave.fit").value();
  th.pixel_type = need<Imf::StringAttribute>(hdr, path, "lenswave.pixelType").value();
  const Imath::Box2i dw = hdr.dataWindow();
  if (dw.min.x != 0 || dw.min.y != 0 || dw.max.x + 1 != th.padded_width || dw.max.y + 1 != th.padded_height)
    throw IoError(path, "data window does not match lenswave.paddedSize");
  if (th.original_width <= 0 || th.original_height <= 0 || th.original_width > th.padded_width ||
      th.original_height > th.padded_height || th.levels < 0 || th.levels > 30)
    throw IoError(path, "impossible sizes or levels in the Lenswave header");
  std::vector<std::string> stored;
  for (auto it = hdr.channels().begin(); it != hdr.channels().end(); ++it) {
    if (it.channel().type != Imf::FLOAT) throw IoError(path, "transform channels must be float32");
    stored.push_back(it.name());
  }
  if (stored.empty()) throw IoError(path, "no channels");
  // OpenEXR lists channels alphabetically; lenswave.channels keeps the
  // input's order (R, G, B rather than B, G, R).
  std::string order = need<Imf::StringAttribute>(hdr, path, "lenswave.channels").value();
  for (size_t start = 0; start <= order.size();) {
    const size_t comma = std::min(order.find(',', start), order.size());
    th.channels.push_back(order.substr(start, comma - start));
    start = comma + 1;
  }
  std::vector<std::string> a = stored, b = th.channels;
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  if (a != b) throw IoError(path, "lenswave.channels does not match the file's channels");
  if (hdr.hasTileDescription()) th.tile_size = hdr.tileDescription().xSize;
  return th;
}

}  // namespace

TransformHeader read_transform_header(const std::string& path) {
  try {
    Imf::InputFile in(path.c_str());
    return parse_header(in.header(), path);
  } catch (const IoError&) {
    throw;
  } catch (const std::exception& e) {
    throw IoError(path, std::string("cannot read OpenEXR: ") + e.what());
  }
}

TransformData read_transform(const std::string& path) {
  try {
    Imf::InputFile in(path.c_str());
    TransformData t;
    t.header = parse_header(in.header(), path);
    const int w = t.header.padded_width, h = t.header.padded_height;
    t.planes.resize(static_cast<size_t>(w) * h * t.header.channels.size());
    Imf::FrameBuffer fb;
    for (size_t c = 0; c < t.header.channels.size(); ++c)
      fb.insert(t.header.channels[c], Imf::Slice(Imf::FLOAT, (char*)t.plane(static_cast<int>(c)), sizeof(float),
                                                 sizeof(float) * static_cast<size_t>(w)));
    in.setFrameBuffer(fb);
    in.readPixels(0, h - 1);
    return t;
  } catch (const IoError&) {
    throw;
  } catch (const std::exception& e) {
    throw IoError(path, std::string("cannot read OpenEXR: ") + e.what());
  }
}

}  // namespace lw
