// lenswave.decompose / lenswave.reconstruct: the balanced transform of an
// array in memory (wavelet/balanced_transform.h), the same size as its
// input, like PyWavelets' wavedec2/waverec2 but in the Figure-1 layout of
// wavelet/plane.h: after L levels the level-L coarse image is the top-left
// (H >> L) x (W >> L), level k's details fill the rest of the top-left
// (H >> (k-1)) x (W >> (k-1)). decompose returns a lenswave.Coefficients
// (python/coefficients.py, an ndarray subclass carrying filter, levels and
// kind), so reconstruct needs nothing repeated; plain arrays still work
// with filter and levels given.
#include <pybind11/eval.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstdint>
#include <optional>

#include "python/bindings.h"
#include "python/coefficients_source.h"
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

pb::object coefficients_class() { return pb::module_::import("lenswave").attr("Coefficients"); }

// The levels decompose uses for `levels` (None: the default depth).
int levels_of(const pb::array& a, const std::string& filter, std::optional<int> levels) {
  if (levels) return *levels;
  const BalancedScheme& s = scheme_of(filter, "decompose");
  return default_depth(static_cast<int>(a.shape(1)), static_cast<int>(a.shape(0)), s);
}

pb::object decompose(const pb::array& a, const std::string& filter, std::optional<int> levels, bool integer,
                     int threads) {
  const pb::dtype dt = a.dtype();
  if (integer && !dtype_is(dt, 'u', 1) && !dtype_is(dt, 'u', 2) && !dtype_is(dt, 'i', 2))
    throw pb::type_error("decompose: integer=True wants uint8, uint16 or int16 data, got " + dtype_name(dt));
  pb::array c = integer              ? run<int32_t>(a, filter, levels, 0, threads, true, "decompose")
                : dtype_is(dt, 'f', 8) ? run<double>(a, filter, levels, 0, threads, true, "decompose")
                                       : run<float>(a, filter, levels, 0, threads, true, "decompose");
  return coefficients_class()(c, filter, levels_of(a, filter, levels), integer ? "integer" : "float");
}

// What reconstruct transforms back: the fields of a Coefficients, checked
// against any given explicitly, or for a plain array those given.
struct TransformFields {
  std::string filter;
  int levels = 0;
};

TransformFields fields_of(const pb::object& coeffs, const pb::array& a, const std::optional<std::string>& filter,
                          std::optional<int> levels) {
  if (pb::isinstance(coeffs, coefficients_class()) && !coeffs.attr("filter").is_none()) {
    const TransformFields known{coeffs.attr("filter").cast<std::string>(), coeffs.attr("levels").cast<int>()};
    if (filter && *filter != known.filter)
      throw WaveletError("reconstruct", "filter '" + *filter + "' disagrees with the coefficients' filter '" +
                                            known.filter + "' (leave it out: decompose recorded it)");
    if (levels && *levels != known.levels)
      throw WaveletError("reconstruct", "levels " + std::to_string(*levels) + " disagrees with the coefficients' " +
                                            std::to_string(known.levels) + " (leave it out: decompose recorded it)");
    const bool integer = coeffs.attr("kind").cast<std::string>() == "integer";
    const pb::dtype dt = a.dtype();
    if (integer != dtype_is(dt, 'i', 4))
      throw WaveletError("reconstruct", std::string("coefficients of the ") + (integer ? "integer" : "float") +
                                            " transform are " + (integer ? "int32" : "float32 or float64") +
                                            ", these are " + dtype_name(dt));
    return known;
  }
  if (!filter || !levels)
    throw pb::value_error("reconstruct: a plain array needs filter and levels (decompose's Coefficients carry them)");
  return {*filter, *levels};
}

pb::array reconstruct(const pb::object& coeffs, const std::optional<std::string>& filter, std::optional<int> levels,
                      int to_level, int threads) {
  const pb::array a = pb::array::ensure(coeffs);
  if (!a) throw pb::type_error("reconstruct: wants an array of coefficients");
  const TransformFields f = fields_of(coeffs, a, filter, levels);
  const pb::dtype dt = a.dtype();
  if (dtype_is(dt, 'i', 4)) return run<int32_t>(a, f.filter, f.levels, to_level, threads, false, "reconstruct");
  if (dtype_is(dt, 'f', 8)) return run<double>(a, f.filter, f.levels, to_level, threads, false, "reconstruct");
  if (dtype_is(dt, 'f', 4)) return run<float>(a, f.filter, f.levels, to_level, threads, false, "reconstruct");
  throw pb::type_error("reconstruct: coefficients are float32, float64 or int32 (decompose's output), got " +
                       dtype_name(dt));
}

}  // namespace

void bind_transform(pb::module_& m) {
  pb::exec(kCoefficientsSource, m.attr("__dict__"));
  m.def("decompose", &decompose, "array"_a, "filter"_a = "short-quadratic", "levels"_a = pb::none(), pb::kw_only(),
        "integer"_a = false, "threads"_a = 0,
        "Balanced transform of an (H, W) or (H, W, C) array (channels last, each on its own), the same shape: "
        "float64 in float64, anything else in float32; integer=True: the reversible integer transform of "
        "uint8/uint16/int16 data, int32 coefficients (exact). H and W must divide by 2^levels; levels=None: the "
        "deepest that keeps the coarse image's short side >= 16. Returns a lenswave.Coefficients: the array "
        "with .filter, .levels, .kind ('float' or 'integer') and .layout, which reconstruct reads.");
  m.def("reconstruct", &reconstruct, "coeffs"_a, "filter"_a = pb::none(), "levels"_a = pb::none(),
        "to_level"_a = 0, pb::kw_only(), "threads"_a = 0,
        "Inverse of decompose: the approximation at to_level, (H >> to_level, W >> to_level[, C]), in the "
        "coefficients' dtype (int32 coefficients: the integer transform, exact). Coefficients from decompose "
        "need nothing else (a filter or levels given that disagrees is a lenswave.Error); a plain array needs "
        "filter and levels.");
}

}  // namespace lw::py
