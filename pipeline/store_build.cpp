#include "pipeline/store_build.h"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <climits>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <stdexcept>

#include "common/atomic_file.h"
#include "common/io_error.h"
#include "pipeline/depthwise_build.h"
#include "pipeline/slice_build.h"
#include "pipeline/source_errors.h"
#include "store/store.h"
#include "store/tile_part.h"
#include "wavelet/error.h"
#include "wavelet/parallel.h"
#include "wavelet/sizing.h"
#include "wavelet/lifting_kernels.h"

namespace lw {

void parse_slice_range(const std::string& s, int* first, int* last) {
  // from_chars: a number too large for int is an error, not a wrapped value.
  const char* b = s.data();
  const char* e = b + s.size();
  int a = 0, z = 0;
  auto r = std::from_chars(b, e, a);
  bool ok = r.ec == std::errc() && r.ptr != b && a >= 0;
  if (ok && r.ptr == e) {
    z = a;
  } else if (ok && *r.ptr == '-') {
    auto r2 = std::from_chars(r.ptr + 1, e, z);
    ok = r2.ec == std::errc() && r2.ptr == e && r2.ptr != r.ptr + 1 && z >= a;
  } else {
    ok = false;
  }
  if (!ok)
    throw std::invalid_argument("--slices wants A-B (0-based, inclusive, each 0.." + std::to_string(INT_MAX) +
                                "), got '" + s + "'");
  *first = a;
  *last = z;
}

namespace {

class Progress {
 public:
  Progress(const StoreBuildOptions& o, int phase, long long total) : o_(o), phase_(phase), total_(total) {}
  void add(long long n) {
    const long long d = done_ += n;
    if (!o_.progress) return;
    const auto now = std::chrono::steady_clock::now();
    std::lock_guard<std::mutex> lock(mu_);
    if (d < total_ && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    o_.progress(phase_, d, total_);
  }

 private:
  const StoreBuildOptions& o_;
  int phase_;
  long long total_;
  std::atomic<long long> done_{0};
  std::mutex mu_;
  std::chrono::steady_clock::time_point last_{};
};

// Runs fn(z) for every slice in [first, last] on `threads` workers.
void for_each_slice(int first, int last, int threads, const std::function<void(int)>& fn) {
  std::atomic<int> next{first};
  std::atomic<bool> failed{false};  // after one error, start no more slices
  const int workers = std::max(1, std::min(threads <= 0 ? hardware_threads() : threads, last - first + 1));
  parallel_for(workers, workers, [&](int, int) {
    for (int z; !failed && (z = next++) <= last;) {
      try {
        fn(z);
      } catch (...) {
        failed = true;
        throw;
      }
    }
  });
}

// The tiles of a part in the order the whole-slice build finishes them
// (rows of the layout in order: tile rows top to bottom, left to right).
std::vector<TileIndex> row_major_tiles(const PartHeader& h) {
  const int T = h.tile_size, tx = (h.padded_width + T - 1) / T, ty = (h.padded_height + T - 1) / T;
  std::vector<TileIndex> order;
  order.reserve(static_cast<size_t>(tx) * ty);
  for (int y = 0; y < ty; ++y)
    for (int x = 0; x < tx; ++x) order.emplace_back(x, y);
  return order;
}

// A streamed slice of an OpenEXR store: its tiles, coded by OpenEXR as they
// finish, into a tile part next to the output (removed afterwards), then
// copied into part `part` of `writer` in the whole-slice build's order, so
// the file is that build's, byte for byte. Disk: the slice's coded size more.
void build_exr_slice_in_whole_order(RowReader& rows, const BalancedScheme& scheme, const BuildOptions& b,
                                    const SliceShape& shape, const PartHeader& header, const std::string& out,
                                    int part, StoreWriter& writer, const ProgressSink& done) {
  const std::vector<TileIndex> order = row_major_tiles(header);
  const std::string path = out + ".slice" + std::to_string(part) + ".tiles";
  struct Remove {
    const std::string& path;
    ~Remove() { std::remove(path.c_str()); }
  } remove{path};
  {
    TilePartWriter tiles(path, header, order);
    build_float_layout_slice(rows, scheme, b.layout, b.fit, shape, [&](int c, int y, int x, int w, const float* v) {
      tiles.put(c, y, x, w, v);
    }, done);
    tiles.commit();
  }
  const TilePartReader reader(path);
  writer.copy_tile_parts(part, {&reader}, order);
}

}  // namespace

void parse_store_choices(const std::string& compression, const std::string& codec, const std::string& transform,
                         const std::string& color, const std::string& out, StoreBuildOptions* o) {
  try {
    o->compression = parse_exr_compression(compression);
    o->codec = codec.empty() ? std::nullopt : std::optional<StoreCodec>(parse_store_codec(codec));
    o->transform = transform.empty() ? std::nullopt : std::optional<TransformKind>(parse_transform_kind(transform));
    o->color = color.empty() ? std::nullopt : std::optional<ColorTransform>(parse_color_transform(color));
  } catch (const std::invalid_argument& e) {
    throw IoError(out, e.what());
  }
}

StoreKind resolve_store_kind(const StoreBuildOptions& o, const SliceInfo& info, const std::string& out) {
  StoreKind k;
  const std::string ext = lower_extension(out);
  k.codec = o.codec ? *o.codec : ext == "exr" ? StoreCodec::kExr : StoreCodec::kCompact;
  if (k.codec == StoreCodec::kExr && ext != "exr")
    throw IoError(out, "an OpenEXR store (--codec exr) is named .exr");
  if (k.codec == StoreCodec::kCompact && ext != "lws")
    throw IoError(out, ext == "exr" ? "a compact store is not an OpenEXR file: name it .lws, or use --codec exr"
                                    : "stores are named .lws (compact) or .exr (float32 OpenEXR)");
  const bool lossless_layout = o.build.fit == Fit::kPad && o.build.layout == Layout::kBalanced;
  if (!o.transform) {
    k.transform = k.codec == StoreCodec::kCompact && is_integer(info.pixel_type) && lossless_layout
                      ? TransformKind::kInteger
                      : TransformKind::kFloat;
  } else if (*o.transform == TransformKind::kInteger) {
    if (k.codec == StoreCodec::kExr)
      throw IoError(out, "the OpenEXR store holds the float transform: --transform integer needs a .lws store");
    if (!is_integer(info.pixel_type))
      throw IoError(out, std::string("--transform integer needs 8- or 16-bit integer input (this is ") +
                             pixel_type_name(info.pixel_type) + ")");
    if (!lossless_layout) throw IoError(out, "--transform integer needs --fit pad and --layout balanced");
    k.transform = TransformKind::kInteger;
  } else {
    k.transform = TransformKind::kFloat;
  }
  const bool rgb = info.channels.size() >= 3;
  if (!o.color) {
    k.color = (k.transform == TransformKind::kInteger && rgb) ? kDefaultColor : ColorTransform::kNone;
  } else {
    k.color = *o.color;
    if (k.color != ColorTransform::kNone && (k.transform != TransformKind::kInteger || !rgb))
      throw IoError(out, std::string("--color ") + color_transform_name(k.color) +
                             " needs RGB(A) input and the integer transform");
  }
  return k;
}

ResolvedBuild resolve_build(const SliceSource& src, const std::string& out, const StoreBuildOptions& o) {
  const SliceInfo& info = src.info();
  const BuildOptions& b = o.build;
  ResolvedBuild r;
  r.kind = resolve_store_kind(o, info, out);
  const bool integer = r.kind.transform == TransformKind::kInteger;
  with_source_wavelet_errors(src.name(0), [&] {
    r.filters = &find_filter_set(!b.filter.empty() ? b.filter : integer ? default_integer_filter_name() : default_filter_name());
    r.levels = resolve_levels(info.width, info.height, *r.filters, info.pixel_type, b.levels, integer);
    if (integer) {
      const BalancedScheme& s = BalancedScheme::of(*r.filters);
      // Through the engine, whose derivations are cached: the streams use the same ones.
      r.gains = {IntegerLineKernel(*r.filters, s.level(1)).lifting().detail_gain,
                 IntegerLineKernel(*r.filters, s.level(2)).lifting().detail_gain};
    }
  });
  r.streaming = b.fit == Fit::kPad && b.layout == Layout::kBalanced;
  return r;
}

PartHeader ResolvedBuild::header(const SliceSource& src, int z, const StoreBuildOptions& o) const {
  const SliceInfo& info = src.info();
  PartHeader h = transform_header(info.width, info.height, info.channels, info.pixel_type, *filters, levels, o.build);
  h.slice = z;
  h.slice_count = src.count();
  h.spacing = o.spacing[0] > 0 ? o.spacing : src.spacing;
  h.source = src.name(z);
  h.geo = src.geo;
  h.compression = o.compression;
  h.codec = kind.codec;
  h.transform = kind.transform;
  h.color = kind.color;
  h.detail_gain = gains;
  if (kind.codec == StoreCodec::kCompact) h.format_version = kCompactStoreFormatVersion;
  return h;
}

StoreBuildStats build_store(const SliceSource& src, const std::string& out, const StoreBuildOptions& o) {
  if (o.depthwise_levels != 0) return build_depthwise_store(src, out, o);
  const auto t0 = std::chrono::steady_clock::now();
  const SliceInfo& info = src.info();
  const BuildOptions& b = o.build;
  const std::string first_name = src.name(0);
  const int count = src.count();
  const int first = o.first_slice, last = o.last_slice < 0 ? count - 1 : o.last_slice;
  if (first < 0 || last >= count || first > last)
    throw IoError(first_name, "--slices " + std::to_string(first) + "-" + std::to_string(last) + " is outside the " +
                                  std::to_string(count) + " slices 0-" + std::to_string(count - 1));
  const ResolvedBuild r = resolve_build(src, out, o);
  const StoreKind kind = r.kind;
  const bool integer = kind.transform == TransformKind::kInteger;
  const FilterSet* filters = r.filters;
  const int levels = r.levels;
  const bool streaming = r.streaming;
  const int W = info.width, H = info.height, C = static_cast<int>(info.channels.size());
  const long long per_slice = static_cast<long long>(W) * H;
  Progress checking(o, 0, per_slice * (last - first + 1)), progress(o, 1, per_slice * (last - first + 1));

  // Pass 1: read every slice once to check it (size, channels, finite
  // values) and find its value range, before any output exists. Integer
  // builds skip it: integers are finite, a compact store's header is
  // written last (the range is found while streaming), and a slice that
  // does not match fails the build before the temporary becomes the store.
  std::vector<float> vmin(count, 0.f), vmax(count, 0.f);
  const double largest = integer ? 0 : largest_float_input(*filters, levels);
  if (!integer) for_each_slice(first, last, b.threads, [&](int z) {
    auto rows = src.open(z);
    std::vector<float> row(static_cast<size_t>(W) * C);
    float lo = INFINITY, hi = -INFINITY;
    bool too_large = false;  // refused once the whole slice is read: a NaN anywhere is named first
    for (int y = 0; y < H; ++y) {
      rows->next(row.data());
      const SampleCheck k = check_finite_and_range(row.data(), row.size(), largest);
      if (k.nonfinite != SampleCheck::kNone && !o.allow_nonfinite)
        throw IoError(src.name(z), "pixel " + std::to_string(k.nonfinite % W) + "," + std::to_string(y) +
                                       " of channel " + info.channels[k.nonfinite / W] +
                                       " is NaN or infinite (--allow-nonfinite stores it anyway)");
      too_large = too_large || k.too_large != SampleCheck::kNone;
      lo = std::min(lo, k.lo);
      hi = std::max(hi, k.hi);
      if (y % 64 == 63 || y == H - 1) checking.add(static_cast<long long>(W) * (y % 64 + 1));
    }
    if (too_large) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "values reach %g; the float transform with %s at %d levels takes magnitudes up to %.3g "
                    "(scale the data, or use fewer --levels)",
                    std::fabs(lo) > std::fabs(hi) ? lo : hi, filters->name.c_str(), levels, largest);
      throw IoError(src.name(z), buf);
    }
    vmin[z] = std::isfinite(lo) ? lo : 0.f;
    vmax[z] = std::isfinite(hi) ? hi : 0.f;
  });

  std::vector<PartHeader> parts;
  for (int z = first; z <= last; ++z) {
    PartHeader h = r.header(src, z, o);
    h.value_min = vmin[z];
    h.value_max = vmax[z];
    parts.push_back(h);
  }
  // Pass 2: transform and write.
  const std::unique_ptr<StoreWriter> writer = create_store(out, parts);
  const BalancedScheme& scheme = BalancedScheme::of(*filters);
  const SliceShape shape{W, H, parts.front().padded_width, parts.front().padded_height, C, levels};  // every part's
  const ProgressSink done = [&](long long n) { progress.add(n); };
  // One way of building for the whole build (slice_build.h), chosen here.
  std::function<void(int part, RowReader& rows, const std::string& name)> build_slice;
  if (integer) {
    build_slice = [&](int part, RowReader& rows, const std::string&) {
      float lo = 0, hi = 0;
      build_integer_slice(rows, scheme, shape, kind.color, [&](int c, int y, int x, int w, const int32_t* v) {
        writer->put(part, c, y, x, w, v);
      }, done, &lo, &hi);
      writer->set_value_range(part, lo, hi);
    };
  } else if (!streaming && !o.whole_slices && kind.codec == StoreCodec::kExr) {
    build_slice = [&](int part, RowReader& rows, const std::string&) {
      build_exr_slice_in_whole_order(rows, scheme, b, shape, parts[part], out, part, *writer, done);
    };
  } else if (streaming || !o.whole_slices) {  // balanced padded slices into any store; other layouts into a .lws
    build_slice = [&](int part, RowReader& rows, const std::string&) {
      build_float_layout_slice(rows, scheme, b.layout, b.fit, shape, [&](int c, int y, int x, int w, const float* v) {
        writer->put(part, c, y, x, w, v);
      }, done);
    };
  } else {
    BuildOptions whole = b;
    whole.levels = levels;
    whole.threads = 1;  // slices are built in parallel instead
    whole.allow_nonfinite = o.allow_nonfinite;
    build_slice = [&, whole](int part, RowReader& rows, const std::string& name) {
      build_whole_slice(rows, info, whole, name, shape, [&](int c, int y, int x, int w, const float* v) {
        writer->put(part, c, y, x, w, v);
      }, done);
    };
  }
  for_each_slice(first, last, b.threads, [&](int z) {
    auto rows = src.open(z);
    build_slice(z - first, *rows, src.name(z));
  });
  writer->commit();

  StoreBuildStats st;
  st.slices = last - first + 1;
  st.levels = levels;
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  st.megapixels = static_cast<double>(per_slice) * st.slices / 1e6;
  return st;
}

}  // namespace lw
