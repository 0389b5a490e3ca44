#include "io/image_io.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "io/atomic_file.h"
#include "io/io_error.h"

namespace lw {
namespace {

OIIO::TypeDesc to_oiio(PixelType t) {
  switch (t) {
    case PixelType::kUInt8: return OIIO::TypeDesc::UINT8;
    case PixelType::kUInt16: return OIIO::TypeDesc::UINT16;
    case PixelType::kInt16: return OIIO::TypeDesc::INT16;
    case PixelType::kHalf: return OIIO::TypeDesc::HALF;
    case PixelType::kFloat: return OIIO::TypeDesc::FLOAT;
  }
  return OIIO::TypeDesc::FLOAT;
}

template <class S>
void deinterleave(const std::vector<S>& src, Image& img) {
  const size_t n = static_cast<size_t>(img.width) * img.height;
  const int ch = img.channels();
  for (int c = 0; c < ch; ++c) {
    float* dst = img.plane(c);
    for (size_t i = 0; i < n; ++i) dst[i] = static_cast<float>(src[i * ch + c]);
  }
}

}  // namespace

bool format_holds_float(const std::string& path) {
  const std::string e = lower_extension(path);
  return e == "exr" || e == "tif" || e == "tiff";
}

Image read_image(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    std::string why = OIIO::geterror();
    if (why.empty()) why = "cannot open image";
    throw IoError(path, why);
  }
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) throw IoError(path, "empty image");
  if (spec.depth > 1) throw IoError(path, "volume (depth > 1) images are not read by this command");
  if (static_cast<long long>(spec.width) * spec.height * spec.nchannels > (1LL << 33))
    throw IoError(path, "image too large to hold in memory");
  Image img;
  img.width = spec.width;
  img.height = spec.height;
  for (int c = 0; c < spec.nchannels; ++c)
    img.channel_names.push_back(c < static_cast<int>(spec.channelnames.size()) ? spec.channelnames[c]
                                                                                : "C" + std::to_string(c));
  const size_t count = static_cast<size_t>(spec.width) * spec.height * spec.nchannels;
  img.planes.resize(count);
  bool ok = false;
  const OIIO::TypeDesc fmt = spec.format;
  if (fmt == OIIO::TypeDesc::UINT8) {
    img.pixel_type = PixelType::kUInt8;
    std::vector<uint8_t> buf(count);
    ok = in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, buf.data());
    if (ok) deinterleave(buf, img);
  } else if (fmt == OIIO::TypeDesc::UINT16) {
    img.pixel_type = PixelType::kUInt16;
    std::vector<uint16_t> buf(count);
    ok = in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT16, buf.data());
    if (ok) deinterleave(buf, img);
  } else if (fmt == OIIO::TypeDesc::INT16) {
    img.pixel_type = PixelType::kInt16;
    std::vector<int16_t> buf(count);
    ok = in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::INT16, buf.data());
    if (ok) deinterleave(buf, img);
  } else if (fmt == OIIO::TypeDesc::HALF || fmt == OIIO::TypeDesc::FLOAT || fmt == OIIO::TypeDesc::DOUBLE) {
    img.pixel_type = fmt == OIIO::TypeDesc::HALF ? PixelType::kHalf : PixelType::kFloat;
    std::vector<float> buf(count);
    ok = in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, buf.data());
    if (ok) deinterleave(buf, img);
  } else {
    throw IoError(path, std::string("unsupported pixel type ") + fmt.c_str() +
                            " (Lenswave reads 8/16-bit unsigned, 16-bit signed, half and float images)");
  }
  if (!ok) throw IoError(path, "cannot read pixels: " + in->geterror());
  return img;
}

void write_image(const std::string& path, const Image& img, PixelType type) {
  if (!is_integer(type) && !format_holds_float(path))
    throw IoError(path, "float output needs a format that holds it: use .exr or .tif");
  AtomicFile file(path);
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw IoError(path, "no image format for this file name: " + OIIO::geterror());
  const int ch = img.channels();
  OIIO::ImageSpec spec(img.width, img.height, ch, to_oiio(type));
  spec.channelnames = img.channel_names;
  if (lower_extension(path) == "exr") spec.attribute("compression", "zip");
  if (!out->open(file.temp_path(), spec)) throw IoError(path, out->geterror());
  const size_t n = static_cast<size_t>(img.width) * img.height;
  std::vector<float> inter(n * ch);
  const double top = pixel_type_max(type), bottom = pixel_type_min(type);
  for (int c = 0; c < ch; ++c) {
    const float* src = img.plane(c);
    for (size_t i = 0; i < n; ++i) {
      float v = src[i];
      if (is_integer(type)) v = static_cast<float>(std::clamp(std::nearbyint(static_cast<double>(v)), bottom, top));
      inter[i * ch + c] = v;
    }
  }
  bool ok;
  if (is_integer(type)) {
    // Exact integers: convert ourselves, OIIO would treat floats as 0..1.
    if (type == PixelType::kUInt8) {
      std::vector<uint8_t> b(inter.size());
      for (size_t i = 0; i < b.size(); ++i) b[i] = static_cast<uint8_t>(inter[i]);
      ok = out->write_image(OIIO::TypeDesc::UINT8, b.data());
    } else if (type == PixelType::kUInt16) {
      std::vector<uint16_t> b(inter.size());
      for (size_t i = 0; i < b.size(); ++i) b[i] = static_cast<uint16_t>(inter[i]);
      ok = out->write_image(OIIO::TypeDesc::UINT16, b.data());
    } else {
      std::vector<int16_t> b(inter.size());
      for (size_t i = 0; i < b.size(); ++i) b[i] = static_cast<int16_t>(inter[i]);
      ok = out->write_image(OIIO::TypeDesc::INT16, b.data());
    }
  } else {
    ok = out->write_image(OIIO::TypeDesc::FLOAT, inter.data());
  }
  if (!ok || !out->close()) throw IoError(path, "cannot write: " + out->geterror());
  file.commit();
}

}  // namespace lw
