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
#include "pipeline/source_errors.h"
#include "store/store.h"
#include "wavelet/error.h"
#include "wavelet/parallel.h"
#include "wavelet/sizing.h"
#include "wavelet/lifting_kernels.h"
#include "wavelet/streaming_decompose.h"
#include "wavelet/streaming_lifting.h"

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

// One slice through the reversible integer transform, streamed: rows are
// rounded to int32 (exact for 8/16-bit input), colour-transformed, padded
// by repeating the last column and row, and pushed through one streaming
// lifting decomposer per channel.
void build_integer_slice(RowReader& rows, const BalancedScheme& scheme, int levels, int W, int H, int PW, int PH, int C,
                         ColorTransform color,
                         const std::function<void(int, int, int, int, const int32_t*)>& put,
                         const std::function<void(long long)>& progress, float* lo, float* hi) {
  int32_t vlo = INT32_MAX, vhi = INT32_MIN;
  std::vector<std::unique_ptr<IntegerStreamingDecomposer>> dec;
  for (int c = 0; c < C; ++c)
    dec.push_back(std::make_unique<IntegerStreamingDecomposer>(
        scheme, PW, PH, levels, [&put, c](int y, int x, int w, const int32_t* v) { put(c, y, x, w, v); }));
  std::vector<float> row(static_cast<size_t>(W) * C);
  std::vector<int32_t> padded(static_cast<size_t>(PW) * C);
  for (int y = 0; y < PH; ++y) {
    if (y < H) {
      rows.next(row.data());
      for (int c = 0; c < C; ++c) {
        int32_t* p = padded.data() + static_cast<size_t>(c) * PW;
        const float* r = row.data() + static_cast<size_t>(c) * W;
        for (int x = 0; x < W; ++x) {
          p[x] = static_cast<int32_t>(std::lrint(r[x]));
          vlo = std::min(vlo, p[x]);
          vhi = std::max(vhi, p[x]);
        }
      }
      if (color != ColorTransform::kNone)
        forward_color(color, padded.data(), padded.data() + PW, padded.data() + 2 * static_cast<size_t>(PW), W);
      for (int c = 0; c < C; ++c) {
        int32_t* p = padded.data() + static_cast<size_t>(c) * PW;
        std::fill(p + W, p + PW, p[W - 1]);  // lossless padding: repeat the last column
      }
    }  // below the image: the last row again
    for (int c = 0; c < C; ++c) dec[c]->push_row(padded.data() + static_cast<size_t>(c) * PW);
    if (y % 64 == 63 || y == PH - 1) progress(static_cast<long long>(W) * std::min(64, y % 64 + 1) * H / PH);
  }
  *lo = static_cast<float>(vlo);
  *hi = static_cast<float>(vhi);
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

StoreBuildStats build_store(const SliceSource& src, const std::string& out, const StoreBuildOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const SliceInfo& info = src.info();
  const BuildOptions& b = o.build;
  const std::string first_name = src.name(0);
  const int count = src.count();
  const int first = o.first_slice, last = o.last_slice < 0 ? count - 1 : o.last_slice;
  if (first < 0 || last >= count || first > last)
    throw IoError(first_name, "--slices " + std::to_string(first) + "-" + std::to_string(last) + " is outside the " +
                                  std::to_string(count) + " slices 0-" + std::to_string(count - 1));
  const StoreKind kind = resolve_store_kind(o, info, out);
  const bool integer = kind.transform == TransformKind::kInteger;
  const FilterSet* filters;
  int levels;
  std::array<double, 2> gains = {1, 1};
  with_source_wavelet_errors(first_name, [&] {
    filters = &find_filter_set(!b.filter.empty() ? b.filter : integer ? default_integer_filter_name() : default_filter_name());
    levels = resolve_levels(info.width, info.height, *filters, info.pixel_type, b.levels, integer);
    if (integer) {
      const BalancedScheme& s = BalancedScheme::of(*filters);
      // Through the engine, whose derivations are cached: the streams below use the same ones.
      gains = {IntegerLineKernel(*filters, s.level(1)).lifting().detail_gain,
               IntegerLineKernel(*filters, s.level(2)).lifting().detail_gain};
    }
  });
  const bool streaming = b.fit == Fit::kPad && b.layout == Layout::kBalanced;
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
    PartHeader h = transform_header(W, H, info.channels, info.pixel_type, *filters, levels, b);
    h.value_min = vmin[z];
    h.value_max = vmax[z];
    h.slice = z;
    h.slice_count = count;
    h.spacing = o.spacing[0] > 0 ? o.spacing : src.spacing;
    h.source = src.name(z);
    h.geo = src.geo;
    h.compression = o.compression;
    h.codec = kind.codec;
    h.transform = kind.transform;
    h.color = kind.color;
    h.detail_gain = gains;
    if (kind.codec == StoreCodec::kCompact) h.format_version = kCompactStoreFormatVersion;
    parts.push_back(h);
  }
  // Pass 2: transform and write.
  const std::unique_ptr<StoreWriter> writer = create_store(out, parts);
  const BalancedScheme& scheme = BalancedScheme::of(*filters);
  for_each_slice(first, last, b.threads, [&](int z) {
    const int part = z - first;
    const int PW = parts[part].padded_width, PH = parts[part].padded_height;
    auto rows = src.open(z);
    if (integer) {
      float lo = 0, hi = 0;
      build_integer_slice(*rows, scheme, levels, W, H, PW, PH, C, kind.color, [&](int c, int y, int x, int w, const int32_t* v) {
        writer->put(part, c, y, x, w, v);
      }, [&](long long n) { progress.add(n); }, &lo, &hi);
      writer->set_value_range(part, lo, hi);
      return;
    }
    if (streaming) {
      std::vector<std::unique_ptr<StreamingDecomposer>> dec;
      for (int c = 0; c < C; ++c)
        dec.push_back(std::make_unique<StreamingDecomposer>(scheme, PW, PH, levels,
                                                            [&, c](int y, int x, int w, const float* v) {
                                                              writer->put(part, c, y, x, w, v);
                                                            }));
      std::vector<float> row(static_cast<size_t>(W) * C), padded(static_cast<size_t>(PW) * C);
      for (int y = 0; y < PH; ++y) {
        if (y < H) {
          rows->next(row.data());
          for (int c = 0; c < C; ++c) {
            float* p = padded.data() + static_cast<size_t>(c) * PW;
            std::copy(row.begin() + static_cast<std::ptrdiff_t>(c) * W, row.begin() + static_cast<std::ptrdiff_t>(c + 1) * W, p);
            std::fill(p + W, p + PW, p[W - 1]);  // lossless padding: repeat the last column
          }
        }  // below the image: the last row again
        for (int c = 0; c < C; ++c) dec[c]->push_row(padded.data() + static_cast<size_t>(c) * PW);
        if (y % 64 == 63 || y == PH - 1) progress.add(static_cast<long long>(W) * std::min(64, y % 64 + 1) * H / PH);
      }
      return;
    }
    Image img;
    img.width = W;
    img.height = H;
    img.channel_names = info.channels;
    img.pixel_type = info.pixel_type;
    img.planes.resize(static_cast<size_t>(W) * H * C);
    std::vector<float> row(static_cast<size_t>(W) * C);
    for (int y = 0; y < H; ++y) {
      rows->next(row.data());
      for (int c = 0; c < C; ++c)
        std::copy(row.begin() + static_cast<std::ptrdiff_t>(c) * W, row.begin() + static_cast<std::ptrdiff_t>(c + 1) * W,
                  img.plane(c) + static_cast<size_t>(y) * W);
    }
    BuildOptions bo = b;
    bo.levels = levels;
    bo.threads = 1;
    bo.allow_nonfinite = o.allow_nonfinite;
    const TransformData t = build_transform(img, bo, src.name(z));
    for (int c = 0; c < C; ++c)
      for (int y = 0; y < PH; ++y) writer->put(part, c, y, 0, PW, t.plane(c) + static_cast<size_t>(y) * PW);
    progress.add(per_slice);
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
