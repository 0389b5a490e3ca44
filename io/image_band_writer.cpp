#include "io/image_band_writer.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <half.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <new>
#include <type_traits>

#include "common/exr_threads.h"
#include "common/io_error.h"
#include "io/image_io.h"
#include "io/tiff_row_sink.h"

namespace lw {

class ImageBandWriter::Sink {
 public:
  virtual ~Sink() = default;
  virtual void write(int y0, const Image& band) = 0;
  virtual void close() = 0;
};

namespace {

// Rounded to the nearest integer (ties to even, as write_image) within
// [lo, hi]; NaN gives lo. In float: every integer of the 16-bit types is
// exact there, and it is the bands' hot loop.
inline float clamp_round(float v, float lo, float hi) {
  const float r = std::nearbyint(v);
  return r >= lo ? (r <= hi ? r : hi) : lo;
}

// OpenEXR scanlines: the header write_image gives (PIZ; integer types as
// half scaled to 0..1, float as float), one writePixels per band.
class ExrSink : public ImageBandWriter::Sink {
 public:
  ExrSink(const std::string& file, const std::string& shown, int width, int height,
          const std::vector<std::string>& channels, PixelType type)
      : shown_(shown), channels_(channels), type_(type) {
    try {
      Imf::Header header(width, height);
      header.compression() = Imf::PIZ_COMPRESSION;
      for (const std::string& name : channels)
        header.channels().insert(name, Imf::Channel(type == PixelType::kFloat ? Imf::FLOAT : Imf::HALF));
      use_all_cores_for_openexr();
      out_ = std::make_unique<Imf::OutputFile>(file.c_str(), header);
    } catch (const std::bad_alloc&) {
      throw;  // the command says what it needs (pipeline/reconstruct_bands.h)
    } catch (const std::exception& e) {
      throw IoError(shown, std::string("cannot write: ") + e.what());
    }
  }
  void write(int y0, const Image& band) override {
    const size_t n = static_cast<size_t>(band.width) * band.height;
    const float scale = is_integer(type_) ? static_cast<float>(1.0 / pixel_type_max(type_)) : 1.0f;
    try {
      Imf::FrameBuffer fb;
      // The slices' origins are row 0 of the image: y0 rows above the band.
      const auto origin = [&](const void* p, size_t sample) {
        return reinterpret_cast<char*>(const_cast<void*>(p)) - static_cast<std::ptrdiff_t>(y0) * band.width * sample;
      };
      if (type_ != PixelType::kFloat) halves_.resize(n * band.channels());
      if (is_integer(type_) && table_.empty()) {
        // Every value an integer type can take, as the half it is written as.
        const int lo = static_cast<int>(pixel_type_min(type_)), hi = static_cast<int>(pixel_type_max(type_));
        table_.resize(static_cast<size_t>(hi - lo) + 1);
        for (int v = lo; v <= hi; ++v) table_[v - lo] = half(static_cast<float>(v) * scale);
      }
      for (int c = 0; c < band.channels(); ++c) {
        const float* src = band.plane(c);
        if (type_ == PixelType::kFloat) {
          fb.insert(channels_[c], Imf::Slice(Imf::FLOAT, origin(src, sizeof(float)), sizeof(float), sizeof(float) * band.width));
          continue;
        }
        half* dst = halves_.data() + c * n;
        if (is_integer(type_)) {
          const float lo = static_cast<float>(pixel_type_min(type_)), hi = static_cast<float>(pixel_type_max(type_));
          for (size_t i = 0; i < n; ++i) dst[i] = table_[static_cast<int>(clamp_round(src[i], lo, hi) - lo)];
        } else {
          for (size_t i = 0; i < n; ++i) dst[i] = half(src[i]);
        }
        fb.insert(channels_[c], Imf::Slice(Imf::HALF, origin(dst, sizeof(half)), sizeof(half), sizeof(half) * band.width));
      }
      out_->setFrameBuffer(fb);
      out_->writePixels(band.height);
    } catch (const std::bad_alloc&) {
      throw;  // the command says what it needs (pipeline/reconstruct_bands.h)
    } catch (const std::exception& e) {
      throw IoError(shown_, std::string("cannot write: ") + e.what());
    }
  }
  void close() override {
    try {
      out_.reset();
    } catch (const std::bad_alloc&) {
      throw;  // the command says what it needs (pipeline/reconstruct_bands.h)
    } catch (const std::exception& e) {
      throw IoError(shown_, std::string("cannot write: ") + e.what());
    }
  }

 private:
  std::string shown_;
  std::vector<std::string> channels_;
  PixelType type_;
  std::unique_ptr<Imf::OutputFile> out_;
  std::vector<half> halves_;
  std::vector<half> table_;  // integer types: half of (value - min), built on the first band
};

// Scanlines to an ImageRowSink (OpenImageIO, or libtiff for TIFF):
// interleaved samples of the file's type (integers
// converted here: OIIO would treat floats as 0..1).
class InterleavedSink : public ImageBandWriter::Sink {
 public:
  InterleavedSink(std::unique_ptr<ImageRowSink> rows, PixelType type) : rows_(std::move(rows)), type_(type) {}
  void write(int y0, const Image& band) override {
    switch (type_) {
      case PixelType::kUInt8: put<uint8_t>(y0, band); break;
      case PixelType::kUInt16: put<uint16_t>(y0, band); break;
      case PixelType::kInt16: put<int16_t>(y0, band); break;
      default: put<float>(y0, band); break;
    }
  }
  void close() override { rows_->close(); }

 private:
  template <class S>
  void put(int y0, const Image& band) {
    const size_t n = static_cast<size_t>(band.width) * band.height;
    const int C = band.channels();
    std::vector<S>& buf = buffer<S>();
    buf.resize(n * C);
    S* dst = buf.data();
    if constexpr (std::is_integral_v<S>) {
      const float lo = static_cast<float>(pixel_type_min(type_)), hi = static_cast<float>(pixel_type_max(type_));
      for (int c = 0; c < C; ++c) {
        const float* src = band.plane(c);
        for (size_t i = 0; i < n; ++i) dst[i * C + c] = static_cast<S>(clamp_round(src[i], lo, hi));
      }
    } else {
      for (int c = 0; c < C; ++c) {
        const float* src = band.plane(c);
        for (size_t i = 0; i < n; ++i) dst[i * C + c] = src[i];
      }
    }
    rows_->write_rows(y0, y0 + band.height, buf.data());
  }
  template <class S>
  std::vector<S>& buffer() {
    if constexpr (std::is_same_v<S, uint8_t>) return u8_;
    else if constexpr (std::is_same_v<S, uint16_t>) return u16_;
    else if constexpr (std::is_same_v<S, int16_t>) return i16_;
    else return f32_;
  }

  std::unique_ptr<ImageRowSink> rows_;
  PixelType type_;
  std::vector<uint8_t> u8_;
  std::vector<uint16_t> u16_;
  std::vector<int16_t> i16_;
  std::vector<float> f32_;
};

}  // namespace

ImageBandWriter::ImageBandWriter(const std::string& path, int width, int height, std::vector<std::string> channel_names,
                                 PixelType type, const GeoReference* geo)
    : path_(path), width_(width), height_(height), channels_(std::move(channel_names)), type_(type), file_(path) {
  if (!is_integer(type) && !format_holds_float(path))
    throw IoError(path, "float output needs a format that holds it: use .exr or .tif");
  const std::string ext = lower_extension(path);
  if (is_integer(type) && pixel_type_bits(type) > 8 && (ext == "pgm" || ext == "ppm" || ext == "pnm"))
    throw IoError(path, std::string(pixel_type_name(type)) +
                            " samples would not survive OpenImageIO's PNM writer: use .png or .tif (or .exr)");
  if (ext == "exr") {
    sink_ = std::make_unique<ExrSink>(file_.temp_path(), path, width, height, channels_, type);
    return;
  }
  ImageFileWrite w;
  w.width = width;
  w.height = height;
  w.channel_names = channels_;
  w.type = type;
  w.geo = ext == "tif" || ext == "tiff" ? geo : nullptr;
  // TIFF through libtiff where it writes what OIIO would: no OIIO start-up.
  if ((ext == "tif" || ext == "tiff") && tiff_row_sink_takes(w))
    sink_ = std::make_unique<InterleavedSink>(create_tiff_row_sink(file_.temp_path(), path, w), type);
  else
    sink_ = std::make_unique<InterleavedSink>(image_backend().create(file_.temp_path(), path, w), type);
}

ImageBandWriter::~ImageBandWriter() = default;

void ImageBandWriter::write(const Image& band) {
  if (band.width != width_ || band.channel_names.size() != channels_.size() || band.height <= 0 ||
      next_row_ + band.height > height_)
    throw IoError(path_, "internal: a band of " + std::to_string(band.width) + "x" + std::to_string(band.height) +
                             " does not fit rows " + std::to_string(next_row_) + ".. of the " + std::to_string(width_) +
                             "x" + std::to_string(height_) + " image");
  sink_->write(next_row_, band);
  next_row_ += band.height;
}

void ImageBandWriter::commit() {
  if (next_row_ != height_)
    throw IoError(path_, "internal: " + std::to_string(next_row_) + " of " + std::to_string(height_) + " rows written");
  sink_->close();
  sink_.reset();
  file_.commit();
}

}  // namespace lw
