#include "io/image_io.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <half.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "common/atomic_file.h"
#include "common/exr_threads.h"
#include "common/io_error.h"
#include "io/png_reader.h"
#include "io/pnm_reader.h"
#include "io/tiff_reader.h"
#include "io/tiff_row_sink.h"

namespace lw {
namespace {

template <class S>
void deinterleave(const std::vector<S>& src, Image& img) {
  const size_t n = static_cast<size_t>(img.width) * img.height;
  const int ch = img.channels();
  for (int c = 0; c < ch; ++c) {
    float* dst = img.plane(c);
    for (size_t i = 0; i < n; ++i) dst[i] = static_cast<float>(src[i * ch + c]);
  }
}

// Samples rounded and clamped for integer types, interleaved.
std::vector<float> interleave(const Image& img, PixelType type) {
  const size_t n = static_cast<size_t>(img.width) * img.height;
  const int ch = img.channels();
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
  return inter;
}

void write_exr(const std::string& file, const std::string& shown, const Image& img, PixelType type) {
  const size_t n = static_cast<size_t>(img.width) * img.height;
  // OpenImageIO's convention for integer data in EXR, kept so files read the
  // same as before: uint8 / 255, uint16 / 65535, int16 / 32767, as half.
  const float scale = is_integer(type) ? static_cast<float>(1.0 / pixel_type_max(type)) : 1.0f;
  try {
    Imf::Header header(img.width, img.height);
    // PIZ: lossless, and on these windows both smaller than ZIP (0.73x) and
    // half its encoding work (callgrind, 512x512 RGB float: 208M against 417M
    // instructions), which is most of what `roi -o x.exr` spends after decoding.
    header.compression() = Imf::PIZ_COMPRESSION;
    Imf::FrameBuffer fb;
    std::vector<std::vector<half>> halves;
    for (int c = 0; c < img.channels(); ++c) {
      const std::string& name = img.channel_names[c];
      const float* src = img.plane(c);
      if (type == PixelType::kFloat) {  // the plane as it is, no copy
        header.channels().insert(name, Imf::Channel(Imf::FLOAT));
        fb.insert(name, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(const_cast<float*>(src)), sizeof(float),
                                   sizeof(float) * img.width));
        continue;
      }
      std::vector<float> v(src, src + n);
      if (is_integer(type)) {
        const double top = pixel_type_max(type), bottom = pixel_type_min(type);
        for (float& x : v) x = static_cast<float>(std::clamp(std::nearbyint(static_cast<double>(x)), bottom, top)) * scale;
      }
      halves.emplace_back(v.begin(), v.end());  // half and the integer types
      header.channels().insert(name, Imf::Channel(Imf::HALF));
      fb.insert(name, Imf::Slice(Imf::HALF, reinterpret_cast<char*>(halves.back().data()), sizeof(half),
                                 sizeof(half) * img.width));
    }
    use_all_cores_for_openexr();
    Imf::OutputFile out(file.c_str(), header);
    out.setFrameBuffer(fb);
    out.writePixels(img.height);
  } catch (const std::exception& e) {
    throw IoError(shown, std::string("cannot write: ") + e.what());
  }
}

}  // namespace

bool format_holds_float(const std::string& path) {
  const std::string e = lower_extension(path);
  return e == "exr" || e == "tif" || e == "tiff";
}

void check_plausible_size(const std::string& path, double declared_bytes, double file_bytes) {
  constexpr double kMaxRatio = 4096, kSlack = 65536;
  if (declared_bytes > file_bytes * kMaxRatio + kSlack) {
    char b[200];
    std::snprintf(b, sizeof b,
                  "declares %.3g bytes of pixels but the file holds %.0f bytes (more than %g:1 compression): "
                  "truncated or corrupt",
                  declared_bytes, file_bytes, kMaxRatio);
    throw IoError(path, b);
  }
}

std::unique_ptr<ImageFileReader> open_image_file(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) throw IoError(path, "no such file");
    throw IoError(path, std::string("cannot open: ") + std::strerror(errno));
  }
  if (S_ISDIR(st.st_mode)) throw IoError(path, "is a folder, not an image");
  if (access(path.c_str(), R_OK) != 0) throw IoError(path, std::string("cannot read: ") + std::strerror(errno));
  if (S_ISREG(st.st_mode) && st.st_size == 0) throw IoError(path, "empty file (0 bytes)");
  // PGM/PPM through libnetpbm, grey and RGB PNG through libpng, grey and
  // RGB TIFF through libtiff, where they read what OIIO would: no OIIO
  // start-up.
  std::unique_ptr<ImageFileReader> in = open_pnm_file(path);
  if (!in) in = open_png_file(path);
  if (!in) in = open_tiff_file(path);
  if (!in) in = image_backend().open(path);
  const ImageFileInfo& s = in->info();
  if (s.width <= 0 || s.height <= 0 || s.channel_names.empty()) throw IoError(path, "empty image");
  if (!s.unsupported_type.empty())
    throw IoError(path, "unsupported pixel type " + s.unsupported_type +
                            " (Lenswave reads 8/16-bit unsigned, 16-bit signed, half and float images)");
  if (S_ISREG(st.st_mode)) check_plausible_size(path, s.declared_bytes, static_cast<double>(st.st_size));
  return in;
}

Image read_image(const std::string& path) {
  auto in = open_image_file(path);
  const ImageFileInfo& spec = in->info();
  if (spec.depth > 1) throw IoError(path, "volume (depth > 1) images are not read by this command");
  const long long nch = static_cast<long long>(spec.channel_names.size());
  if (static_cast<long long>(spec.width) * spec.height * nch > (1LL << 33))
    throw IoError(path, "image too large to hold in memory");
  Image img;
  img.width = spec.width;
  img.height = spec.height;
  img.channel_names = spec.channel_names;
  img.pixel_type = spec.pixel_type;
  const size_t count = static_cast<size_t>(spec.width) * spec.height * nch;
  img.planes.resize(count);
  const auto read = [&](auto sample) {
    std::vector<decltype(sample)> buf(count);
    in->read_rows(0, spec.height, img.pixel_type, buf.data());
    deinterleave(buf, img);
  };
  switch (img.pixel_type) {
    case PixelType::kUInt8: read(uint8_t{}); break;
    case PixelType::kUInt16: read(uint16_t{}); break;
    case PixelType::kInt16: read(int16_t{}); break;
    default: read(float{}); break;
  }
  return img;
}

void write_image(const std::string& path, const Image& img, PixelType type, const GeoReference* geo) {
  if (!is_integer(type) && !format_holds_float(path))
    throw IoError(path, "float output needs a format that holds it: use .exr or .tif");
  const std::string ext = lower_extension(path);
  // Debian's OpenImageIO 2.4 writes 16-bit PNM samples wrongly (8-bit maxval,
  // or scrambled values with oiio:BitsPerSample 16; oiiotool alike).
  if (is_integer(type) && pixel_type_bits(type) > 8 && (ext == "pgm" || ext == "ppm" || ext == "pnm"))
    throw IoError(path, std::string(pixel_type_name(type)) +
                            " samples would not survive OpenImageIO's PNM writer: use .png or .tif (or .exr)");
  AtomicFile file(path);
  if (ext == "exr") {
    write_exr(file.temp_path(), path, img, type);
    file.commit();
    return;
  }
  const std::vector<float> inter = interleave(img, type);
  ImageFileWrite w;
  w.width = img.width;
  w.height = img.height;
  w.channel_names = img.channel_names;
  w.type = type;
  w.geo = ext == "tif" || ext == "tiff" ? geo : nullptr;  // the one format here with georeferencing
  // Grey and RGB TIFF with libtiff directly, as ImageBandWriter writes them
  // (the same bytes); the rest through OpenImageIO.
  const auto write_file = [&] {
    if ((ext == "tif" || ext == "tiff") && tiff_row_sink_takes(w)) {
      const std::unique_ptr<ImageRowSink> rows = create_tiff_row_sink(file.temp_path(), path, w);
      rows->write_rows(0, w.height, w.pixels);
      rows->close();
    } else {
      image_backend().write(file.temp_path(), path, w);
    }
  };
  // Exact integers: converted here, OIIO would treat floats as 0..1.
  const auto put = [&](auto sample) {
    std::vector<decltype(sample)> b(inter.size());
    for (size_t i = 0; i < b.size(); ++i) b[i] = static_cast<decltype(sample)>(inter[i]);
    w.pixels = b.data();
    write_file();
  };
  switch (type) {
    case PixelType::kUInt8: put(uint8_t{}); break;
    case PixelType::kUInt16: put(uint16_t{}); break;
    case PixelType::kInt16: put(int16_t{}); break;
    case PixelType::kHalf:
    case PixelType::kFloat:  // already float
      w.pixels = inter.data();
      write_file();
      break;
  }
  file.commit();
}

}  // namespace lw
