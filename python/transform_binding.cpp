// lenswave.decompose / lenswave.reconstruct: the balanced transform of an
// array in memory (wavelet/balanced_transform.h), the same size as its
// input, like PyWavelets' wavedec2/waverec2 but in the Figure-1 layout of
// wavelet/plane.h: after L levels the level-L coarse image is the top-left
// (H >> L) x (W >> L), level k's details fill the rest of the top-left
// (H >> (k-1)) x (W >> (k-1)).
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstdint>
#include <optional>

#include "python/bindings.h"
#include "python/numpy_image.h"
#include "wavelet/balanced_transform.h"
#include "wavelet/error.h"
#include "wavelet/filter_set.h"
#include "wavelet/sizing.h"

namespace lw::py {
namespace pb = pybind11;
using namespace pybind11::literals;

namespace {

const BalancedScheme& scheme_of(const std::string& filter, const char* operation) {
  try {
    return BalancedScheme::of(find_filter_set(filter));
  } catch (const WaveletError& e) {
    throw WaveletError(operation, e.reason());
  }
}

// The default depth for an exact size: the deepest the size divides into
// whose coarse image keeps a short side of at least 16 (as the CLI's default).
int default_depth(int width, int height, const BalancedScheme& s) {
  int levels = 1;
  check_levels(width, height, 1, s, "decompose");
  for (int l = 2; (std::min(width, height) >> l) >= 16; ++l) {
    try {
      check_levels(width, height, l, s, "decompose");
    } catch (const WaveletError&) {
      break;
    }
    levels = l;
  }
  return levels;
}

// Transforms every channel plane with the engine, then hands back the
// top-left (W >> to_level) x (H >> to_level) of each in the input's shape.
template <class T>
pb::array run(const pb::array& a, const std::string& filter, std::optional<int> levels, int to_level, int threads,
              bool forward, const char* operation) {
  int W = 0, H = 0, C = 0;
  pb::array_t<T> planes_array = array_to_planes<T>(a, &W, &H, &C, operation);
  T* planes = planes_array.mutable_data();
  const BalancedScheme& s = scheme_of(filter, operation);
  if (!forward && !levels) throw pb::value_error(std::string(operation) + ": levels is needed to reconstruct");
  const int L = levels ? *levels : default_depth(W, H, s);
  if (!forward && (to_level < 0 || to_level > L))
    throw WaveletError(operation, "to_level " + std::to_string(to_level) + " is outside 0.." + std::to_string(L));
  const int ow = forward ? W : W >> to_level, oh = forward ? H : H >> to_level;
  std::vector<pb::ssize_t> shape = {oh, ow};
  if (a.ndim() == 3) shape.push_back(C);
  const size_t n = static_cast<size_t>(W) * H;
  {
    pb::gil_scoped_release nogil;
    BalancedTransform2D<T> engine(s, {threads});
    for (int c = 0; c < C; ++c) {
      const PlaneView<T> p{planes + c * n, W, W, H};
      if (forward) engine.decompose(p, L);
      else engine.reconstruct(p, L, to_level);
    }
  }
  if (C == 1 && ow == W) return planes_array.attr("reshape")(pb::make_tuple(H, W));  // one whole plane: no copy
  pb::array_t<T> out(shape);
  T* dst = out.mutable_data();
  {
    pb::gil_scoped_release nogil;
    for (int c = 0; c < C; ++c)
      for (int y = 0; y < oh; ++y)
        for (int x = 0; x < ow; ++x) dst[(static_cast<size_t>(y) * ow + x) * C + c] = planes[c * n + static_cast<size_t>(y) * W + x];
  }
  return std::move(out);
}

pb::array decompose(const pb::array& a, const std::string& filter, std::optional<int> levels, bool integer,
                    int threads) {
  const pb::dtype dt = a.dtype();
  if (integer) {
    if (!dtype_is(dt, 'u', 1) && !dtype_is(dt, 'u', 2) && !dtype_is(dt, 'i', 2))
      throw pb::type_error("decompose: integer=True wants uint8, uint16 or int16 data, got " + dtype_name(dt));
    return run<int32_t>(a, filter, levels, 0, threads, true, "decompose");
  }
  if (dtype_is(dt, 'f', 8)) return run<double>(a, filter, levels, 0, threads, true, "decompose");
  return run<float>(a, filter, levels, 0, threads, true, "decompose");
}

pb::array reconstruct(const pb::array& coeffs, const std::string& filter, std::optional<int> levels, int to_level,
                      int threads) {
  const pb::dtype dt = coeffs.dtype();
  if (dtype_is(dt, 'i', 4)) return run<int32_t>(coeffs, filter, levels, to_level, threads, false, "reconstruct");
  if (dtype_is(dt, 'f', 8)) return run<double>(coeffs, filter, levels, to_level, threads, false, "reconstruct");
  if (dtype_is(dt, 'f', 4)) return run<float>(coeffs, filter, levels, to_level, threads, false, "reconstruct");
  throw pb::type_error("reconstruct: coefficients are float32, float64 or int32 (decompose's output), got " +
                       dtype_name(dt));
}

}  // namespace

void bind_transform(pb::module_& m) {
  m.def("decompose", &decompose, "array"_a, "filter"_a = "short-quadratic", "levels"_a = pb::none(), pb::kw_only(),
        "integer"_a = false, "threads"_a = 0,
        "Balanced transform of an (H, W) or (H, W, C) array (channels last, each on its own), the same shape: "
        "float64 in float64, anything else in float32; integer=True: the reversible integer transform of "
        "uint8/uint16/int16 data, int32 coefficients (exact). H and W must divide by 2^levels; levels=None: the "
        "deepest that keeps the coarse image's short side >= 16.");
  m.def("reconstruct", &reconstruct, "coeffs"_a, "filter"_a = "short-quadratic", "levels"_a = pb::none(),
        "to_level"_a = 0, pb::kw_only(), "threads"_a = 0,
        "Inverse of decompose (same filter and levels): the approximation at to_level, (H >> to_level, W >> "
        "to_level[, C]), in the coefficients' dtype (int32 coefficients: the integer transform, exact).");
}

}  // namespace lw::py
