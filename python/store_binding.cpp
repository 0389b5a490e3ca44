// lenswave.open / lenswave.build / Store: the same io/ calls as the command
// line's info, reconstruct, roi and build (cli/cmd_*.cpp), with numpy arrays
// in place of image files and the GIL released while they run.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

#include "common/atomic_file.h"
#include "common/io_error.h"
#include "io/image_io.h"
#include "pipeline/store_build.h"
#include "store/remote/http_byte_source.h"
#include "store/remote/request_options.h"
#include "store/remote/url.h"
#include "store/store.h"
#include "pipeline/reconstruct.h"
#include "pipeline/reconstruct_bands.h"
#include "pipeline/transform_build.h"
#include "python/array_slice_source.h"
#include "python/bindings.h"
#include "python/numpy_image.h"

namespace lw::py {
namespace pb = pybind11;
using namespace pybind11::literals;

namespace {

// The memory this process may take: the smaller of physical memory and
// its address-space limit.
double memory_available() {
  double bytes = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * sysconf(_SC_PAGESIZE);
  rlimit r{};
  if (getrlimit(RLIMIT_AS, &r) == 0 && r.rlim_cur != RLIM_INFINITY) bytes = std::min(bytes, static_cast<double>(r.rlim_cur));
  return bytes;
}

// A whole level as one numpy array needs the whole reconstruction in
// memory (pipeline/reconstruct.h) plus the array. Where that cannot fit, or
// did not (std::bad_alloc), one line says how much it needs and what to use
// instead: MemoryError. Called with the GIL held.
double whole_array_bytes(const PartHeader& h, int level) {
  const LevelExtent e = reconstructed_extent(h, level);
  return whole_level_bytes(h, level) + static_cast<double>(e.width) * e.height * h.channels.size() * sizeof(float);
}

// reconstruct()'s: the array (float for half, converted after) and the
// band buffers (pipeline/reconstruct_bands.h).
double banded_array_bytes(const PartHeader& h, int level) {
  const LevelExtent e = reconstructed_extent(h, level);
  const double sample = level == 0 && is_integer(h.pixel_type) ? pixel_type_bits(h.pixel_type) / 8 : sizeof(float);
  return static_cast<double>(e.width) * e.height * h.channels.size() * sample +
         band_reconstruction_bytes(h, level, 0);
}

[[noreturn]] void whole_array_memory_error(const std::string& call, const StoreReader& store, int part, int level,
                                           double (*bytes_of)(const PartHeader&, int) = whole_array_bytes) {
  const PartHeader& h = store.header(part);
  const auto mib = [](double b) { return std::to_string(static_cast<long long>(b / (1 << 20)) + 1); };
  const LevelExtent e = reconstructed_extent(h, level);
  std::string m = call + "(level=" + std::to_string(level) + "): the " + std::to_string(e.width) + "x" +
                  std::to_string(e.height) + " array needs about " + mib(bytes_of(h, level)) +
                  " MiB, more than this process can take (" + mib(memory_available()) + " MiB); use ";
  int coarser = level + 1;
  while (coarser < h.levels && bytes_of(h, coarser) > memory_available() / 2) ++coarser;
  if (coarser <= h.levels)
    m += call + "(level=" + std::to_string(coarser) + ") (about " + mib(bytes_of(h, coarser)) + " MiB), ";
  m += "roi() for a window, or `lenswave reconstruct " + store.name() + " --level " + std::to_string(level) +
       " -o out.tif`, which writes by bands in bounded memory";
  PyErr_SetString(PyExc_MemoryError, m.c_str());
  throw pb::error_already_set();
}

// Runs `reconstruct` (a whole level of `part`, GIL released) unless it
// cannot fit; a std::bad_alloc becomes the same MemoryError.
template <class F>
Image whole_level(const std::string& call, const StoreReader& store, int part, int level, F&& reconstruct) {
  const PartHeader& h = store.header(part);
  if (level >= 0 && level <= h.levels && whole_array_bytes(h, level) > memory_available())
    whole_array_memory_error(call, store, part, level);
  try {
    pb::gil_scoped_release nogil;
    return reconstruct();
  } catch (const std::bad_alloc&) {
  }
  whole_array_memory_error(call, store, part, level);
}

// An open store. Reads are thread-safe, so Python threads may share one.
class Store {
 public:
  explicit Store(const std::string& path) {
    pb::gil_scoped_release nogil;
    reader_ = open_store(path);
  }
  // A URL with its own request options (headers, CA file, no verification).
  Store(const std::string& url, const RequestOptions& options) {
    pb::gil_scoped_release nogil;
    reader_ = open_store(std::make_shared<HttpByteSource>(url, options));
  }
  const StoreReader& reader() const { return *reader_; }
  const PartHeader& header() const { return reader_->header(0); }

  // The whole padded level-d image, where roi()'s x, y live; its top-left
  // ceil(H / 2^d) x ceil(W / 2^d) is reconstruct(d).
  pb::array context(int level, int slice) const {
    const int part = part_of_slice(*reader_, slice);
    const Image img = whole_level("context", *reader_, part, level,
                                  [&] { return reconstruct_level(*reader_, part, level, false); });
    return image_to_array(img, PixelType::kFloat);
  }

  // As `lenswave roi STORE --context-level D --at X,Y --size N --levels R --keep F -o x.tif`.
  // A window too large for the process as one array: the same one-line
  // MemoryError as whole_level's, pointing at the banded command.
  pb::array roi(int level, int x, int y, int size, int levels_up, int slice, double keep) const {
    const int part = part_of_slice(*reader_, slice);
    // The window's working copies and the array, about 12 bytes a sample;
    // keep < 1 adds its footprint's magnitudes (8 bytes a sample).
    const double side = std::ldexp(static_cast<double>(size), std::clamp(levels_up, 0, 62));
    const double bytes = side * side * reader_->header(part).channels.size() * (keep < 1 ? 20 : 12);
    const auto too_big = [&] {
      const auto mib = [](double b) { return std::to_string(static_cast<long long>(b / (1 << 20)) + 1); };
      const std::string n = std::to_string(static_cast<long long>(side));
      const std::string m = "roi(size=" + std::to_string(size) + ", levels_up=" + std::to_string(levels_up) + "): the " +
                            n + "x" + n + " array needs about " + mib(bytes) + " MiB, more than this process can take (" +
                            mib(memory_available()) + " MiB); use a smaller size or levels_up, or `lenswave roi " +
                            reader_->name() + " --context-level " + std::to_string(level) + " --at " +
                            std::to_string(x) + "," + std::to_string(y) + " --size " + std::to_string(size) +
                            " --levels " + std::to_string(levels_up) + (keep < 1 ? " --keep " + pb::str(pb::float_(keep)).cast<std::string>() : "") +
                            " -o out.tif`, which writes by bands in bounded memory";
      PyErr_SetString(PyExc_MemoryError, m.c_str());
      throw pb::error_already_set();
    };
    if (bytes > memory_available()) too_big();
    Image img;
    try {
      pb::gil_scoped_release nogil;
      const RoiRequest r{level, x, y, size, size, levels_up};
      img = reconstruct_roi(*reader_, part, r, keep);
    } catch (const std::bad_alloc&) {
      too_big();
    }
    return image_to_array(img, PixelType::kFloat);
  }

  // As `lenswave reconstruct STORE --level K --slice S -o OUT`: level 0 in
  // the input's pixel type, other levels float32 (what the CLI writes).
  // Band by band as the command line writes its file (reconstruct_bands.h),
  // each band written straight into the array: memory is the array plus a
  // few bands, whatever the level's size, and reused from band to band
  // (fresh pages cost more than the transform here).
  pb::array reconstruct(int level, int slice) const {
    const int part = part_of_slice(*reader_, slice);
    const PartHeader& h = reader_->header(part);
    if (level < 0 || level > h.levels)
      throw IoError(reader_->name(), "level " + std::to_string(level) + " is outside 0.." + std::to_string(h.levels));
    if (banded_array_bytes(h, level) > memory_available())
      whole_array_memory_error("reconstruct", *reader_, part, level, banded_array_bytes);
    const PixelType type = level == 0 ? h.pixel_type : PixelType::kFloat;
    const LevelExtent e = reconstructed_extent(h, level);
    pb::array out;
    try {
      out = new_image_array(e.width, e.height, static_cast<int>(h.channels.size()), type);
    } catch (pb::error_already_set& err) {
      if (!err.matches(PyExc_MemoryError)) throw;
      whole_array_memory_error("reconstruct", *reader_, part, level, banded_array_bytes);  // the one-line reason
    }
    void* data = out.mutable_data();
    try {
      pb::gil_scoped_release nogil;
      const int rows = default_band_rows(h, level);
      // The store's tile cache held to the bands' share for the call (as
      // the command line sizes it), never raised: the level's whole
      // coefficients would otherwise stay decoded beside the array.
      TileCache& cache = reader_->cache();
      const size_t budget = cache.byte_budget(), bands = band_cache_bytes(h, level, rows);
      if (bands < budget) cache.set_byte_budget(bands);
      struct Restore {
        TileCache& cache;
        size_t budget;
        ~Restore() { cache.set_byte_budget(budget); }
      } restore{cache, budget};
      reconstruct_level_bands(*reader_, part, level, rows,
                              [&](int y0, const Image& band) { write_band(band, type, y0, data); });
    } catch (const std::bad_alloc&) {
      whole_array_memory_error("reconstruct", *reader_, part, level, banded_array_bytes);
    }
    return type == PixelType::kHalf ? out.attr("astype")("float16") : out;
  }

 private:
  std::shared_ptr<const StoreReader> reader_;
};

const char* numpy_dtype_name(PixelType t) {
  switch (t) {
    case PixelType::kUInt8: return "uint8";
    case PixelType::kUInt16: return "uint16";
    case PixelType::kInt16: return "int16";
    case PixelType::kHalf: return "float16";
    case PixelType::kFloat: break;
  }
  return "float32";
}

// An array source as (S, H, W, C), C-contiguous: `axes` says what the
// array's axes are (y, x: rows, columns; z: slices; c: channels).
pb::array slices_of(const pb::array& a, std::optional<std::string> axes) {
  if (!axes) {
    if (a.ndim() == 2) axes = "yx";
    else if (a.ndim() == 4) axes = "zyxc";
    else if (a.ndim() == 3)
      throw pb::value_error(
          "build: a 3D array is either slices or channels: pass axes='zyx' (S, H, W) or axes='yxc' (H, W, C)");
    else
      throw pb::value_error("build: wants a 2D, 3D or 4D array, got " + std::to_string(a.ndim()) + " dimensions");
  }
  if (*axes != "yx" && *axes != "yxc" && *axes != "zyx" && *axes != "zyxc")
    throw pb::value_error("build: axes is one of 'yx', 'yxc', 'zyx', 'zyxc', got '" + *axes + "'");
  if (static_cast<size_t>(a.ndim()) != axes->size())
    throw pb::value_error("build: axes='" + *axes + "' wants a " + std::to_string(axes->size()) + "D array, got " +
                          std::to_string(a.ndim()) + "D");
  const bool z = (*axes)[0] == 'z', c = axes->back() == 'c';
  pb::ssize_t shape[4] = {1, 0, 0, 1};
  int i = 0;
  if (z) shape[0] = a.shape(i++);
  shape[1] = a.shape(i++);
  shape[2] = a.shape(i++);
  if (c) shape[3] = a.shape(i++);
  for (pb::ssize_t s : shape)
    if (s < 1) throw pb::value_error("build: the array is empty");
  if (shape[1] > (1 << 30) || shape[2] > (1 << 30) || shape[0] > (1 << 30) || shape[3] > 4096)
    throw pb::value_error("build: the array is too large");
  const pb::module_ np = pb::module_::import("numpy");
  return np.attr("ascontiguousarray")(a).attr("reshape")(pb::make_tuple(shape[0], shape[1], shape[2], shape[3]));
}

Store build(const pb::object& source, const pb::object& path, const std::optional<std::string>& filter,
            std::optional<int> levels, const std::optional<std::string>& axes,
            const std::optional<std::vector<std::string>>& channel_names, const std::optional<std::string>& transform,
            const std::optional<std::string>& color, const std::optional<std::string>& codec, const std::string& fit,
            const std::string& layout, int tile_size, const std::string& compression, int threads,
            const std::optional<std::array<float, 3>>& spacing, bool allow_nonfinite) {
  const std::string out = path_of(path);
  StoreBuildOptions o;
  o.build.filter = filter.value_or("");
  o.build.levels = levels.value_or(-1);
  o.build.threads = threads;
  o.build.tile_size = tile_size;
  o.allow_nonfinite = allow_nonfinite;
  // The command line's option checks (CLI11's ranges in cli/cmd_build.cpp).
  if (tile_size < 8 || tile_size > 4096) throw pb::value_error("build: tile_size must be within 8..4096");
  if (spacing) {
    const auto positive = [](float v) { return v > 0 && std::isfinite(v); };  // as the command line's --spacing
    if (!(positive((*spacing)[0]) && positive((*spacing)[1]) && positive((*spacing)[2])))
      throw pb::value_error("build: spacing wants three positive numbers (x, y, z)");
    o.spacing = *spacing;
  }
  std::unique_ptr<SliceSource> src;
  if (pb::isinstance<pb::array>(source)) {
    pb::array a = slices_of(pb::reinterpret_borrow<pb::array>(source), axes);
    PixelType type = pixel_type_of(a.dtype(), "build");
    if (type == PixelType::kHalf) a = a.attr("astype")("float32");  // the store keeps half as its type, float32 here
    const int C = static_cast<int>(a.shape(3));
    std::vector<std::string> names = channel_names ? *channel_names : default_channel_names(C);
    if (static_cast<int>(names.size()) != C)
      throw pb::value_error("build: " + std::to_string(names.size()) + " channel names for " + std::to_string(C) +
                            " channels");
    src = std::make_unique<ArraySliceSource>(a, type, std::move(names));
  } else {
    if (axes) throw pb::value_error("build: axes is for array sources");
    std::vector<std::string> inputs;
    if (pb::isinstance<pb::str>(source) || pb::hasattr(source, "__fspath__")) {
      inputs.push_back(path_of(source));
    } else if (pb::isinstance<pb::sequence>(source)) {
      for (const pb::handle& p : source) inputs.push_back(path_of(p));
      if (inputs.empty()) throw pb::value_error("build: the list of inputs is empty");
    } else {
      throw pb::type_error("build: source is a numpy array, a path, or a list of paths");
    }
    pb::gil_scoped_release nogil;
    src = open_slices(inputs);
    // As `lenswave build`: the output may be none of the inputs, nor a file they name.
    for (int i = 0; i < src->count(); ++i) inputs.push_back(src->name(i));
    refuse_output_over_input(out, inputs);
  }
  {
    pb::gil_scoped_release nogil;
    // The words parsed after the input is opened, where build_store parsed
    // them when they were strings, fit and layout last as there: a bad layout
    // is lenswave.Error ("layout: ..."), a bad fit ValueError, as they were.
    parse_store_choices(compression, codec.value_or(""), transform.value_or(""), color.value_or(""), out, &o);
    o.build.layout = parse_layout(layout);
    o.build.fit = parse_fit(fit);
    build_store(*src, out, o);
  }
  src.reset();  // drops the array with the GIL held
  return Store(out);
}

}  // namespace

std::string path_of(const pb::handle& p) {
  const pb::object s = pb::module_::import("os").attr("fspath")(p);
  if (!pb::isinstance<pb::str>(s)) throw pb::type_error("file names are str or os.PathLike of str");
  return s.cast<std::string>();
}

void bind_store(pb::module_& m) {
  pb::class_<Store>(m, "Store",
                    "An open Lenswave store (.lws or .exr). Arrays come back C-contiguous, (H, W) for one channel or "
                    "(H, W, C), in the input's units.")
      .def_property_readonly("path", [](const Store& s) { return s.reader().name(); })
      .def_property_readonly(
          "shape", [](const Store& s) { return pb::make_tuple(s.header().original_height, s.header().original_width); },
          "(height, width) of the original image")
      .def_property_readonly(
          "padded_shape", [](const Store& s) { return pb::make_tuple(s.header().padded_height, s.header().padded_width); },
          "(height, width) of the transform")
      .def_property_readonly("levels", [](const Store& s) { return s.header().levels; })
      .def_property_readonly("slices", [](const Store& s) { return s.reader().parts(); },
                             "slices (or time steps) held in this file")
      .def_property_readonly("first_slice", [](const Store& s) { return s.header().slice; })
      .def_property_readonly("channels", [](const Store& s) { return static_cast<int>(s.header().channels.size()); })
      .def_property_readonly("channel_names", [](const Store& s) { return pb::tuple(pb::cast(s.header().channels)); })
      .def_property_readonly("filter", [](const Store& s) { return s.header().filter; })
      .def_property_readonly("spacing",
                             [](const Store& s) {
                               const auto& v = s.header().spacing;
                               return pb::make_tuple(v[0], v[1], v[2]);
                             },
                             "voxel size (x, y, z)")
      .def_property_readonly("dtype", [](const Store& s) { return pb::dtype::from_args(pb::str(numpy_dtype_name(s.header().pixel_type))); },
                             "numpy dtype of the input's pixels (reconstruct(0) returns it)")
      .def_property_readonly("transform", [](const Store& s) { return std::string(transform_kind_name(s.header().transform)); })
      .def("context", &Store::context, "level"_a, "slice"_a = 0,
           "float32 approximation at `level`, the whole padded (H >> level, W >> level) image that roi's x, y index")
      .def("roi", &Store::roi, "level"_a, "x"_a, "y"_a, "size"_a = 32, "levels_up"_a = 1, "slice"_a = 0, "keep"_a = 1.0,
           "float32 (size * 2^levels_up)^2 window at level - levels_up of the size x size window at x, y of "
           "context(level); keep < 1 uses only that fraction of the coefficients it reads (as `lenswave roi`)")
      .def("reconstruct", &Store::reconstruct, "level"_a = 0, "slice"_a = 0,
           "level 0: the image in its own dtype; level K > 0: float32, ceil(H / 2^K) x ceil(W / 2^K) "
           "(as `lenswave reconstruct`)")
      .def("__repr__", [](const Store& s) {
        const PartHeader& h = s.header();
        return "<lenswave.Store '" + s.reader().name() + "' " + std::to_string(h.original_height) + "x" +
               std::to_string(h.original_width) + "x" + std::to_string(h.channels.size()) + " " +
               numpy_dtype_name(h.pixel_type) + ", " + std::to_string(s.reader().parts()) + " slice(s), " + h.filter +
               ", " + std::to_string(h.levels) + " levels>";
      });

  m.def(
      "open",
      [](const pb::object& path, const std::vector<std::string>& headers, const std::string& cacert, bool insecure) {
        const std::string where = path_of(path);
        if (!is_remote_location(where)) return Store(where);
        RequestOptions o = request_options();  // $LENSWAVE_HTTP_HEADERS included
        for (const std::string& h : headers) {
          check_header(h);  // std::invalid_argument -> ValueError
          o.headers.push_back(h);
        }
        if (!cacert.empty()) o.cacert = cacert;
        o.insecure = o.insecure || insecure;
        return Store(where, o);
      },
      "path"_a, pb::kw_only(), "headers"_a = std::vector<std::string>{}, "cacert"_a = "", "insecure"_a = false,
      "Opens a store made by `lenswave build` or lenswave.build: a path, or an http://, https:// or s3://bucket/key "
      "URL of a .lws store (one request to open; tiles fetched as windows need them). headers: extra request "
      "headers \"Name: value\" (e.g. \"Authorization: Bearer TOKEN\"; also one a line in $LENSWAVE_HTTP_HEADERS), "
      "sent to the store's own host only; cacert: a PEM file of CAs for https; insecure: no TLS verification. "
      "s3:// uses AWS_ACCESS_KEY_ID, AWS_SECRET_ACCESS_KEY, AWS_SESSION_TOKEN, AWS_REGION, AWS_ENDPOINT_URL.");
  m.def("build", &build, "source"_a, "path"_a, "filter"_a = pb::none(), "levels"_a = pb::none(), pb::kw_only(),
        "axes"_a = pb::none(), "channel_names"_a = pb::none(), "transform"_a = pb::none(), "color"_a = pb::none(),
        "codec"_a = pb::none(), "fit"_a = "pad", "layout"_a = "balanced", "tile_size"_a = 64, "compression"_a = "zip",
        "threads"_a = 0, "spacing"_a = pb::none(), "allow_nonfinite"_a = false,
        "Builds the store `path` (.lws or .exr) as `lenswave build` does, from a numpy array or from files (a path "
        "or a list of paths: images, a folder, a glob, a multi-page TIFF, NIfTI), and returns it opened. An array "
        "is (H, W); (H, W, C) with axes='yxc'; (S, H, W) with axes='zyx'; (S, H, W, C). filter=None, transform=None "
        "and color=None mean the command line's defaults (bior2.2 with the integer transform for 8/16-bit data in a "
        ".lws, short-quadratic otherwise).");
}

}  // namespace lw::py
