// liblenswave_oiio.so: io/image_backend.h implemented with OpenImageIO (and
// libtiff for the GeoTIFF tags OIIO does not report). Loaded on first use by
// io/image_backend.cpp; nothing else in Lenswave includes OIIO.
#include <OpenImageIO/filter.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>


#include <algorithm>
#include <cmath>
#include <cctype>

#include "io/geotiff_tags.h"
#include "io/image_backend.h"
#include "common/io_error.h"
#include "io/quiet_png.h"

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

std::string first_line(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  const size_t nl = s.find('\n');
  return nl == std::string::npos ? s : s.substr(0, nl);
}

// OIIO's reason (its first line), with libpng's own message where it kept
// one, or `fallback` when there is none. geterror() clears the error, so it
// is read once.
std::string reason(const std::string& oiio, const char* fallback) {
  std::string why = first_line(oiio);
  const std::string png = take_png_message();
  if (!png.empty() && png.find(why) != std::string::npos) why = "libpng: " + png;  // the same, with its chunk
  else if (!png.empty() && why.find(png) == std::string::npos) why += why.empty() ? "libpng: " + png : " (libpng: " + png + ")";
  return why.empty() ? fallback : why;
}

bool is_tiff(const std::string& format) { return format == "tiff"; }

ImageFileInfo info_of(const OIIO::ImageSpec& spec) {
  ImageFileInfo s;
  s.width = spec.width;
  s.height = spec.height;
  s.depth = spec.depth;
  for (int c = 0; c < spec.nchannels; ++c)
    s.channel_names.push_back(c < static_cast<int>(spec.channelnames.size()) && !spec.channelnames[c].empty()
                                  ? spec.channelnames[c]
                                  : "C" + std::to_string(c));
  const OIIO::TypeDesc t = spec.format;
  if (t == OIIO::TypeDesc::UINT8) s.pixel_type = PixelType::kUInt8;
  else if (t == OIIO::TypeDesc::UINT16) s.pixel_type = PixelType::kUInt16;
  else if (t == OIIO::TypeDesc::INT16) s.pixel_type = PixelType::kInt16;
  else if (t == OIIO::TypeDesc::HALF) s.pixel_type = PixelType::kHalf;
  else if (t == OIIO::TypeDesc::FLOAT || t == OIIO::TypeDesc::DOUBLE) s.pixel_type = PixelType::kFloat;
  else s.unsupported_type = t.c_str();
  s.tile_width = spec.tile_width;
  s.tile_height = spec.tile_height;
  // Bits per sample as stored (1-bit and 4-bit TIFFs decode to uint8).
  const int bits = spec.get_int_attribute("oiio:BitsPerSample", static_cast<int>(t.size() * 8));
  s.declared_bytes = static_cast<double>(spec.width) * spec.height * std::max(1, spec.depth) * spec.nchannels *
                     std::max(1, bits) / 8.0;
  return s;
}

class OiioReader : public ImageFileReader {
 public:
  OiioReader(std::unique_ptr<OIIO::ImageInput> in, std::string path) : in_(std::move(in)), path_(std::move(path)) {
    info_ = info_of(in_->spec());
  }
  const ImageFileInfo& info() const override { return info_; }
  int subimages() override {
    int n = 1;
    while (in_->seek_subimage(n, 0)) ++n;
    in_->seek_subimage(subimage_, 0);
    return n;
  }
  void seek(int subimage) override {
    if (!in_->seek_subimage(subimage, 0))
      throw IoError(path_, "cannot read page " + std::to_string(subimage) + ": " + reason(in_->geterror(), "no such page"));
    subimage_ = subimage;
    info_ = info_of(in_->spec());
  }
  GeoReference georef() const override { return is_tiff(in_->format_name()) ? read_geotiff_tags(path_) : GeoReference{}; }
  void read_rows(int y0, int y1, PixelType type, void* out) override {
    const OIIO::ImageSpec& s = in_->spec();
    const OIIO::TypeDesc t = is_integer(type) ? to_oiio(type) : OIIO::TypeDesc::FLOAT;
    bool ok;
    if (s.tile_width > 0)
      ok = in_->read_tiles(subimage_, 0, s.x, s.x + s.width, s.y + y0, s.y + y1, 0, 1, 0, s.nchannels, t, out);
    else
      ok = in_->read_scanlines(subimage_, 0, s.y + y0, s.y + y1, 0, 0, s.nchannels, t, out);
    if (!ok)
      throw IoError(path_, "cannot read rows " + std::to_string(y0) + ".." + std::to_string(y1 - 1) + " (truncated or corrupt): " +
                               reason(in_->geterror(), "the file ends early or is corrupt"));
  }
  bool read_tile_columns(int y0, int y1, int x0, int x1, PixelType type, void* out) override {
    const OIIO::ImageSpec& s = in_->spec();
    if (s.tile_width <= 0) return false;
    const OIIO::TypeDesc t = is_integer(type) ? to_oiio(type) : OIIO::TypeDesc::FLOAT;
    if (!in_->read_tiles(subimage_, 0, s.x + x0, s.x + x1, s.y + y0, s.y + y1, 0, 1, 0, s.nchannels, t, out))
      throw IoError(path_, "cannot read rows " + std::to_string(y0) + ".." + std::to_string(y1 - 1) + " (truncated or corrupt): " +
                               reason(in_->geterror(), "the file ends early or is corrupt"));
    return true;
  }

 private:
  std::unique_ptr<OIIO::ImageInput> in_;
  std::string path_;
  ImageFileInfo info_;
  int subimage_ = 0;
};

// The ImageSpec write() and create() open a file with.
OIIO::ImageSpec spec_of(const std::string& file, const ImageFileWrite& im) {
  OIIO::ImageSpec spec(im.width, im.height, static_cast<int>(im.channel_names.size()), to_oiio(im.type));
  spec.channelnames = im.channel_names;
  // The samples are the file's own (see open()): written as they are, not
  // divided by alpha.
  spec.attribute("oiio:UnassociatedAlpha", 1);
  // Classic TIFF offsets are 32-bit: past ~4 GiB (compression may not
  // help), BigTIFF, which libtiff and GDAL read alike.
  const std::string ext = OIIO::Filesystem::extension(file, false);
  const double bytes = static_cast<double>(im.width) * im.height * im.channel_names.size() * to_oiio(im.type).size();
  if ((ext == "tif" || ext == "tiff" || ext == "TIF" || ext == "TIFF") && bytes > 3.5 * (1ull << 30))
    spec.attribute("tiff:bigtiff", 1);
  return spec;
}

class OiioRowSink : public ImageRowSink {
 public:
  OiioRowSink(std::unique_ptr<OIIO::ImageOutput> out, std::string file, std::string shown, const ImageFileWrite& im)
      : out_(std::move(out)), file_(std::move(file)), shown_(std::move(shown)), type_(im.type) {
    if (im.geo && im.geo->valid) geo_ = *im.geo;
  }
  void write_rows(int y0, int y1, const void* pixels) override {
    const OIIO::TypeDesc t = is_integer(type_) ? to_oiio(type_) : OIIO::TypeDesc::FLOAT;
    if (!out_->write_scanlines(y0, y1, 0, t, pixels))
      throw IoError(shown_, "cannot write rows " + std::to_string(y0) + ".." + std::to_string(y1 - 1) + ": " +
                                reason(out_->geterror(), "write failed"));
  }
  void close() override {
    if (!out_->close()) throw IoError(shown_, "cannot write: " + (reason(out_->geterror(), "write failed")));
    out_.reset();
    if (geo_.valid) write_geotiff_tags(file_, shown_, geo_);
  }

 private:
  std::unique_ptr<OIIO::ImageOutput> out_;
  std::string file_, shown_;
  PixelType type_;
  GeoReference geo_;
};

class OiioBackend : public ImageBackend {
 public:
  std::unique_ptr<ImageFileReader> open(const std::string& path) const override {
    // Samples as the file holds them: OpenImageIO would otherwise
    // premultiply colour by unassociated alpha (PNG, TIFF), and a store
    // built from an RGBA PNG would not give the file's pixels back.
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path, &config);
    if (!in) throw IoError(path, "not an image OpenImageIO can read: " + (reason(OIIO::geterror(), "unknown format")));
    return std::make_unique<OiioReader>(std::move(in), path);
  }

  void write(const std::string& file, const std::string& shown, const ImageFileWrite& im) const override {
    auto out = OIIO::ImageOutput::create(file);
    if (!out) throw IoError(shown, "no image format for this file name: " + (reason(OIIO::geterror(), "unknown extension")));
    const OIIO::ImageSpec spec = spec_of(file, im);
    if (!out->open(file, spec)) throw IoError(shown, (reason(out->geterror(), "cannot create the file")));
    const bool ok = out->write_image(is_integer(im.type) ? to_oiio(im.type) : OIIO::TypeDesc::FLOAT, im.pixels);
    if (!ok || !out->close()) throw IoError(shown, "cannot write: " + (reason(out->geterror(), "write failed")));
    out.reset();
    if (im.geo && im.geo->valid) write_geotiff_tags(file, shown, *im.geo);
  }

  std::unique_ptr<ImageRowSink> create(const std::string& file, const std::string& shown,
                                       const ImageFileWrite& im) const override {
    auto out = OIIO::ImageOutput::create(file);
    if (!out) throw IoError(shown, "no image format for this file name: " + (reason(OIIO::geterror(), "unknown extension")));
    if (!out->open(file, spec_of(file, im))) throw IoError(shown, (reason(out->geterror(), "cannot create the file")));
    return std::make_unique<OiioRowSink>(std::move(out), file, shown, im);
  }

  std::vector<float> resize(const float* src, int w, int h, int nw, int nh) const override {
    OIIO::ImageBuf in(OIIO::ImageSpec(w, h, 1, OIIO::TypeDesc::FLOAT), const_cast<float*>(src));
    OIIO::ImageBuf out(OIIO::ImageSpec(nw, nh, 1, OIIO::TypeDesc::FLOAT));
    OIIO::ImageBufAlgo::resize(out, in);
    std::vector<float> r(static_cast<size_t>(nw) * nh);
    out.get_pixels(OIIO::ROI(0, nw, 0, nh), OIIO::TypeDesc::FLOAT, r.data());
    return r;
  }

  // As ImageBufAlgo::resize picks its default filter and support (OIIO
  // 2.4's get_resize_filter and resize_): output row y is centred on source
  // row floor((y + 0.5) h / nh) and reads radius rows either side, clamped
  // to the image; one row more each side for the float rounding of that
  // centre (rows beyond those read change nothing).
  void resize_source_rows(int w, int h, int nw, int nh, int y0, int y1, int* sy0, int* sy1) const override {
    const float wratio = float(nw) / float(w), hratio = float(nh) / float(h);
    const char* name = wratio > 1.0f || hratio > 1.0f ? "blackman-harris" : "lanczos3";
    float width = 6;
    for (int i = 0, e = OIIO::Filter2D::num_filters(); i < e; ++i) {
      OIIO::FilterDesc fd;
      OIIO::Filter2D::get_filterdesc(i, &fd);
      if (std::string(fd.name) == name) width = fd.width * std::max(1.0f, wratio);
    }
    const int radius = static_cast<int>(std::ceil((width / 2.0f) / hratio)) + 1;
    const auto centre = [&](int y) { return static_cast<int>(std::floor((float(y) + 0.5f) * (1.0f / float(nh)) * float(h))); };
    *sy0 = std::clamp(centre(y0) - radius, 0, h - 1);
    *sy1 = std::clamp(centre(y1 - 1) + radius, 0, h - 1) + 1;
  }

  // A source ImageBuf of only rows [sy0, sy1) (its data window) in the
  // whole image's display window, and an output of rows [y0, y1) in the
  // resized one's: resize_ maps coordinates through the display windows and
  // clamps to them, so each output pixel sums the very samples, with the
  // very weights, that the whole resize does.
  void resize_rows(const float* src, int w, int h, int sy0, int sy1, int nw, int nh, int y0, int y1,
                   float* out) const override {
    OIIO::ImageSpec in_spec(w, sy1 - sy0, 1, OIIO::TypeDesc::FLOAT);
    in_spec.y = sy0;
    in_spec.full_x = in_spec.full_y = 0;
    in_spec.full_width = w;
    in_spec.full_height = h;
    OIIO::ImageBuf in(in_spec, const_cast<float*>(src));
    OIIO::ImageSpec out_spec(nw, y1 - y0, 1, OIIO::TypeDesc::FLOAT);
    out_spec.y = y0;
    out_spec.full_x = out_spec.full_y = 0;
    out_spec.full_width = nw;
    out_spec.full_height = nh;
    OIIO::ImageBuf dst(out_spec, out);
    OIIO::ImageBufAlgo::resize(dst, in, "", 0.0f, OIIO::ROI(0, nw, y0, y1));
  }

  std::vector<std::string> extensions() const override {
    // "tiff:tif,tx;jpeg:jpg,jpe,jpeg;..."
    std::vector<std::string> out;
    const std::string list = OIIO::get_string_attribute("extension_list");
    size_t i = 0;
    while (i < list.size()) {
      size_t colon = list.find(':', i), semi = list.find(';', i);
      if (semi == std::string::npos) semi = list.size();
      if (colon != std::string::npos && colon < semi) {
        size_t j = colon + 1;
        while (j < semi) {
          size_t comma = std::min(list.find(',', j), semi);
          out.push_back(list.substr(j, comma - j));
          j = comma + 1;
        }
      }
      i = semi + 1;
    }
    return out;
  }
};

}  // namespace
}  // namespace lw

extern "C" __attribute__((visibility("default"))) const lw::ImageBackend* lenswave_oiio_backend() {
  static const lw::OiioBackend backend;
  return &backend;
}
