#include "python/numpy_image.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace lw::py {
namespace {

template <class S>
void fill_interleaved(const Image& img, S* dst, double bottom, double top, bool round) {
  const size_t n = static_cast<size_t>(img.width) * img.height;
  const int C = img.channels();
  for (int c = 0; c < C; ++c) {
    const float* src = img.plane(c);
    for (size_t i = 0; i < n; ++i) {
      const double v = round ? std::clamp(std::nearbyint(static_cast<double>(src[i])), bottom, top) : src[i];
      dst[i * C + c] = static_cast<S>(v);
    }
  }
}

template <class S>
pb::array_t<S> empty_array(int width, int height, int channels) {
  std::vector<pb::ssize_t> shape = {height, width};
  if (channels > 1) shape.push_back(channels);
  return pb::array_t<S>(shape);
}

template <class S>
pb::array typed_array(const Image& img, double bottom, double top, bool round) {
  std::vector<pb::ssize_t> shape = {img.height, img.width};
  if (img.channels() > 1) shape.push_back(img.channels());
  pb::array_t<S> out(shape);
  S* dst = out.mutable_data();
  {
    pb::gil_scoped_release nogil;
    fill_interleaved(img, dst, bottom, top, round);
  }
  return std::move(out);
}

template <class T, class S>
void planes_from(const S* src, size_t n, int C, T* dst) {
  for (int c = 0; c < C; ++c)
    for (size_t i = 0; i < n; ++i) dst[static_cast<size_t>(c) * n + i] = static_cast<T>(src[i * C + c]);
}

}  // namespace

bool dtype_is(const pb::dtype& dt, char kind, int size) {
  return dt.kind() == kind && dt.itemsize() == size && dt.attr("isnative").cast<bool>();
}

std::string dtype_name(const pb::dtype& dt) { return dt.attr("name").cast<std::string>(); }

PixelType pixel_type_of(const pb::dtype& dt, const std::string& what) {
  if (dtype_is(dt, 'u', 1)) return PixelType::kUInt8;
  if (dtype_is(dt, 'u', 2)) return PixelType::kUInt16;
  if (dtype_is(dt, 'i', 2)) return PixelType::kInt16;
  if (dtype_is(dt, 'f', 2)) return PixelType::kHalf;
  if (dtype_is(dt, 'f', 4) || dtype_is(dt, 'f', 8)) return PixelType::kFloat;
  throw pb::type_error(what + ": dtype " + dtype_name(dt) +
                       " is not a pixel type Lenswave stores (uint8, uint16, int16, float16, float32, float64)");
}

pb::array new_image_array(int width, int height, int channels, PixelType type) {
  switch (type) {
    case PixelType::kUInt8: return empty_array<uint8_t>(width, height, channels);
    case PixelType::kUInt16: return empty_array<uint16_t>(width, height, channels);
    case PixelType::kInt16: return empty_array<int16_t>(width, height, channels);
    case PixelType::kHalf:
    case PixelType::kFloat: break;
  }
  return empty_array<float>(width, height, channels);
}

void write_band(const Image& band, PixelType type, int y0, void* array_data) {
  const size_t at = static_cast<size_t>(y0) * band.width * band.channels();
  const double lo = is_integer(type) ? pixel_type_min(type) : 0, hi = is_integer(type) ? pixel_type_max(type) : 0;
  switch (type) {
    case PixelType::kUInt8: return fill_interleaved(band, static_cast<uint8_t*>(array_data) + at, lo, hi, true);
    case PixelType::kUInt16: return fill_interleaved(band, static_cast<uint16_t*>(array_data) + at, lo, hi, true);
    case PixelType::kInt16: return fill_interleaved(band, static_cast<int16_t*>(array_data) + at, lo, hi, true);
    case PixelType::kHalf:
    case PixelType::kFloat: break;
  }
  fill_interleaved(band, static_cast<float*>(array_data) + at, 0, 0, false);
}

pb::array image_to_array(const Image& img, PixelType type) {
  switch (type) {
    case PixelType::kUInt8: return typed_array<uint8_t>(img, pixel_type_min(type), pixel_type_max(type), true);
    case PixelType::kUInt16: return typed_array<uint16_t>(img, pixel_type_min(type), pixel_type_max(type), true);
    case PixelType::kInt16: return typed_array<int16_t>(img, pixel_type_min(type), pixel_type_max(type), true);
    case PixelType::kHalf: return typed_array<float>(img, 0, 0, false).attr("astype")("float16");
    case PixelType::kFloat: break;
  }
  return typed_array<float>(img, 0, 0, false);
}

template <class T>
pb::array_t<T> array_to_planes(const pb::array& a, int* width, int* height, int* channels, const std::string& what) {
  if (a.ndim() != 2 && a.ndim() != 3)
    throw pb::value_error(what + ": wants an (H, W) or (H, W, C) array, got " + std::to_string(a.ndim()) + " dimensions");
  if (a.shape(0) < 1 || a.shape(1) < 1 || (a.ndim() == 3 && a.shape(2) < 1))
    throw pb::value_error(what + ": the array is empty");
  if (a.shape(0) > (1 << 30) || a.shape(1) > (1 << 30)) throw pb::value_error(what + ": the array is too large");
  *height = static_cast<int>(a.shape(0));
  *width = static_cast<int>(a.shape(1));
  *channels = a.ndim() == 3 ? static_cast<int>(a.shape(2)) : 1;
  const size_t n = static_cast<size_t>(*width) * *height;
  pb::array_t<T> planes({static_cast<pb::ssize_t>(*channels), static_cast<pb::ssize_t>(*height),
                         static_cast<pb::ssize_t>(*width)});
  T* dst = planes.mutable_data();
  // Any real dtype and any strides: numpy makes the C-contiguous copy of
  // that dtype, the loop below converts.
  const auto convert = [&](auto tag) {
    using S = decltype(tag);
    const auto c = pb::array_t<S, pb::array::c_style | pb::array::forcecast>::ensure(a);
    if (!c) throw pb::type_error(what + ": cannot read the array as " + dtype_name(pb::dtype::of<S>()));
    const S* src = c.data();
    pb::gil_scoped_release nogil;
    planes_from(src, n, *channels, dst);
  };
  const pb::dtype dt = a.dtype();
  if (dt.kind() == 'b' || dt.kind() == 'c' || dt.kind() == 'O' || dt.kind() == 'U' || dt.kind() == 'S' ||
      dt.kind() == 'V' || dt.kind() == 'M' || dt.kind() == 'm')
    throw pb::type_error(what + ": wants a real numeric array, got dtype " + dtype_name(dt));
  if (dtype_is(dt, 'u', 1)) convert(uint8_t{});
  else if (dtype_is(dt, 'u', 2)) convert(uint16_t{});
  else if (dtype_is(dt, 'i', 2)) convert(int16_t{});
  else if (dtype_is(dt, 'i', 4)) convert(int32_t{});
  else if (dtype_is(dt, 'f', 4)) convert(float{});
  else convert(double{});  // float64 and every other real type (float16, int8, int64, ...)
  return planes;
}

template pb::array_t<float> array_to_planes<float>(const pb::array&, int*, int*, int*, const std::string&);
template pb::array_t<double> array_to_planes<double>(const pb::array&, int*, int*, int*, const std::string&);
template pb::array_t<int32_t> array_to_planes<int32_t>(const pb::array&, int*, int*, int*, const std::string&);

}  // namespace lw::py
