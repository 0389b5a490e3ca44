// numpy arrays <-> the core's images. Shapes follow numpy's image habit:
// (H, W) for one channel, (H, W, C) with channels last; io/ and wavelet/
// keep channel-after-channel planes (common/image.h).
#pragma once
#include <pybind11/numpy.h>

#include <string>
#include <vector>

#include "common/image.h"

namespace lw::py {

namespace pb = pybind11;

// A native-order numpy dtype of this kind ('u', 'i', 'f') and item size.
bool dtype_is(const pb::dtype& dt, char kind, int size);
// numpy's name of a dtype ("uint8", "float32", ...).
std::string dtype_name(const pb::dtype& dt);

// The store's pixel type of a numpy dtype: uint8, uint16, int16, float16
// (half), float32; float64 is stored as float32. Throws TypeError (via
// pybind11::type_error) naming `what` for any other dtype.
PixelType pixel_type_of(const pb::dtype& dt, const std::string& what);

// `img` as a C-contiguous array of (H, W) or (H, W, C). Integer types are
// rounded and clamped to their range as the command line writes them
// (io/image_io.cpp); half comes back as float16, float as float32.
pb::array image_to_array(const Image& img, PixelType type);

// A new C-contiguous (H, W) or (H, W, C) array for an image of `type`
// (half as float32: convert the filled array), not filled.
pb::array new_image_array(int width, int height, int channels, PixelType type);
// Writes `band` (rows y0 .. y0 + band.height of the image) into `array`'s
// data (`new_image_array(width, height, band.channels(), type)`), rounded
// and clamped as image_to_array. Needs no GIL.
void write_band(const Image& band, PixelType type, int y0, void* array_data);

// Planes (channel after channel, row-major) of an (H, W) or (H, W, C)
// array as a new (C, H, W) array of T. numpy allocates it (large arrays on
// huge pages: fresh small pages cost more than a transform here) and it is
// filled once, without zeroing first. Throws ValueError for other shapes.
template <class T>
pb::array_t<T> array_to_planes(const pb::array& a, int* width, int* height, int* channels, const std::string& what);

}  // namespace lw::py
