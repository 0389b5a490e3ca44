// `lenswave bench transform`: in-memory timings as one JSON object.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "cli/commands.h"
#include "cli/request_flags.h"
#include "common/io_error.h"
#include "store/remote/remote_counters.h"
#include "store/remote/url.h"
#include "store/store.h"
#include "pipeline/reconstruct.h"
#include "pipeline/transform_build.h"
#include "wavelet/balanced_transform.h"
#include "wavelet/parallel.h"
#include "wavelet/roi.h"
#include "wavelet/sizing.h"

namespace lw::cli {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

struct BenchArgs {
  int width = 4096, height = 4096, levels = 5, threads = 0, roi_windows = 300;
  std::string filter = "short-quadratic";
};

void run_transform_bench(const BenchArgs& a) {
  const BalancedScheme& s = BalancedScheme::of(a.filter);
  check_levels(a.width, a.height, a.levels, s, "bench");
  const int threads = a.threads > 0 ? a.threads : hardware_threads();
  const size_t n = static_cast<size_t>(a.width) * a.height;
  // A smooth field plus noise: the kind of data the transform sees.
  std::vector<float> original(n), work(n);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> noise(-8.f, 8.f);
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      original[static_cast<size_t>(y) * a.width + x] =
          128.f + 100.f * std::sin(x * 0.01f) * std::cos(y * 0.013f) + noise(rng);
  BalancedTransform2D<float> engine(s, {threads});
  PlaneView<float> p{work.data(), a.width, a.width, a.height};
  // Warm-up: touches the scratch plane once (first writes to fresh pages are slow).
  std::memcpy(work.data(), original.data(), n * sizeof(float));
  engine.decompose(p, a.levels);
  engine.reconstruct(p, a.levels);
  std::vector<double> dec, rec;
  const auto start = std::chrono::steady_clock::now();
  while (dec.size() < 3 || (dec.size() < 15 && seconds_since(start) < 3.0)) {
    std::memcpy(work.data(), original.data(), n * sizeof(float));
    auto t0 = std::chrono::steady_clock::now();
    engine.decompose(p, a.levels);
    dec.push_back(seconds_since(t0));
    t0 = std::chrono::steady_clock::now();
    engine.reconstruct(p, a.levels);
    rec.push_back(seconds_since(t0));
  }
  // ROI: 32x32 windows of the coarsest context, r = min(4, L) levels up,
  // rebuilt from the stored transform (the context is not reused).
  engine.decompose(p, a.levels);
  const int d = a.levels, r = std::min(4, d);
  const int side = std::min({32, a.width >> d, a.height >> d});
  RoiReconstructor<float> roi(s, a.width, a.height, a.levels);
  PlaneSource<float> src(PlaneView<const float>{work.data(), a.width, a.width, a.height});
  std::vector<float> out(static_cast<size_t>(side << r) * (side << r));
  std::vector<double> roi_us;
  std::uniform_int_distribution<int> wx(0, (a.width >> d) - side), wy(0, (a.height >> d) - side);
  for (int i = 0; i < a.roi_windows + 5; ++i) {
    const RoiRequest q{d, wx(rng), wy(rng), side, side, r};
    const auto t0 = std::chrono::steady_clock::now();
    roi.reconstruct(src, q, PlaneView<float>{out.data(), side << r, side << r, side << r});
    if (i >= 5) roi_us.push_back(seconds_since(t0) * 1e6);
  }
  const double mpix = static_cast<double>(n) / 1e6;
  std::printf(
      "{\"width\": %d, \"height\": %d, \"levels\": %d, \"filter\": \"%s\", \"threads\": %d, "
      "\"decompose_mpix_s\": %.1f, \"reconstruct_mpix_s\": %.1f, \"roi_us\": %.1f, "
      "\"roi_window\": \"%dx%d at level %d -> %dx%d at level %d\", \"runs\": %zu}\n",
      a.width, a.height, a.levels, a.filter.c_str(), threads, mpix / median(dec), mpix / median(rec),
      median(roi_us), side, side, d, side << r, side << r, d - r, dec.size());
}

struct StoreBenchArgs {
  std::string store;
  int context_level = -1, levels_up = -1, size = 32, slice = 0, windows = 50;
};

// What one step of a remote read cost: its time and the counters' change.
struct RemoteStep {
  double ms = 0;
  RemoteCounters c;
};

std::string remote_step_json(const char* name, const RemoteStep& s) {
  char b[256];
  std::snprintf(b, sizeof b,
                "\"%s\": {\"ms\": %.1f, \"requests\": %llu, \"bytes\": %llu, \"waves\": %llu, \"retries\": %llu}", name,
                s.ms, static_cast<unsigned long long>(s.c.requests), static_cast<unsigned long long>(s.c.bytes),
                static_cast<unsigned long long>(s.c.waves), static_cast<unsigned long long>(s.c.retries));
  return b;
}

// The counters since the remote section: the timed loop's requests.
std::string totals_json() {
  const RemoteCounters c = remote_counters();
  char b[256];
  std::snprintf(b, sizeof b,
                ", \"requests\": %llu, \"bytes\": %llu, \"waves\": %llu, \"max_in_flight\": %llu, \"retries\": %llu",
                static_cast<unsigned long long>(c.requests), static_cast<unsigned long long>(c.bytes),
                static_cast<unsigned long long>(c.waves), static_cast<unsigned long long>(c.max_in_flight),
                static_cast<unsigned long long>(c.retries));
  return b;
}

template <class F>
RemoteStep remote_step(F&& f) {
  reset_remote_counters();
  const auto t0 = std::chrono::steady_clock::now();
  f();
  RemoteStep s;
  s.ms = seconds_since(t0) * 1e3;
  s.c = remote_counters();
  return s;
}

// Window and context reads from a store as the viewer makes them, each with
// an empty tile cache (the OS file cache stays warm: the file was just read).
// For a URL, first what the viewer's first frames cost on the network: the
// open, a cold window, its neighbour, a slice step after a prefetch.
void run_store_bench(const StoreBenchArgs& a) {
  const bool remote = is_remote_location(a.store);
  const std::string shown = remote ? mask_url(a.store) : a.store;
  std::unique_ptr<StoreReader> store;
  const RemoteStep open = remote_step([&] { store = open_store(a.store); });
  const int part = part_of_slice(*store, a.slice);
  const PartHeader& h = store->header(part);
  const int d = a.context_level, r = a.levels_up;
  if (d < 0 || d > h.levels) throw IoError(shown, "--context-level must be within 0.." + std::to_string(h.levels));
  if (r < 0 || r > d) throw IoError(shown, "--levels must be within 0.." + std::to_string(d) + " (the context level)");
  const int wd = h.padded_width >> d, hd = h.padded_height >> d;
  if (a.size < 1 || a.size > std::min(wd, hd))
    throw IoError(shown, "--size must be within 1.." + std::to_string(std::min(wd, hd)) + " at level " + std::to_string(d));
  if (a.windows < 1) throw IoError(shown, "--windows must be at least 1");
  std::string remote_json;
  if (remote) {
    // The middle of the image, its right-hand neighbour half a window on,
    // and the same window one slice on after the viewer's prefetch of it.
    const RoiRequest cold{d, (wd - a.size) / 2, (hd - a.size) / 2, a.size, a.size, r};
    RoiRequest next = cold;
    next.x = std::min(wd - a.size, cold.x + std::max(1, a.size / 2));
    const RemoteStep cold_step = remote_step([&] { reconstruct_roi(*store, part, cold); });
    const RemoteStep next_step = remote_step([&] { reconstruct_roi(*store, part, next); });
    remote_json = ", \"remote\": {" + remote_step_json("open", open) + ", " + remote_step_json("cold_window", cold_step) +
                  ", " + remote_step_json("neighbour_window", next_step);
    if (store->parts() > 1) {
      const int step_part = (part + 1) % store->parts();
      const int C = static_cast<int>(h.channels.size());
      std::vector<int> channels(C);
      for (int c = 0; c < C; ++c) channels[c] = c;
      const RoiReconstructor<float> plan(BalancedScheme::of(h.filter), h.padded_width, h.padded_height, h.levels);
      const RemoteStep prefetch = remote_step([&] { store->prefetch(step_part, channels, plan.footprint(cold, false)); });
      const RemoteStep step = remote_step([&] { reconstruct_roi(*store, step_part, cold); });
      remote_json += ", " + remote_step_json("slice_prefetch", prefetch) + ", " + remote_step_json("slice_step", step);
    }
    remote_json += "}";
    reset_remote_counters();
  }
  const int C = static_cast<int>(h.channels.size());
  // Decode speed: every tile of the slice, all channels, from cold.
  store->clear_cache();
  std::vector<float> plane(static_cast<size_t>(h.padded_width) * h.padded_height);
  auto t0 = std::chrono::steady_clock::now();
  for (int c = 0; c < C; ++c) store->read(part, c, {0, 0, h.padded_width, h.padded_height}, plane.data(), h.padded_width);
  const double decode_s = seconds_since(t0);
  std::vector<double> ctx_ms, roi_ms, roi_ctx_ms;
  Image context;
  for (int i = 0; i < 5; ++i) {
    store->clear_cache();
    t0 = std::chrono::steady_clock::now();
    context = reconstruct_level(*store, part, d, false);
    ctx_ms.push_back(seconds_since(t0) * 1e3);
  }
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> wx(0, wd - a.size), wy(0, hd - a.size);
  long long tiles = 0;
  for (int i = 0; i < a.windows; ++i) {
    const RoiRequest q{d, wx(rng), wy(rng), a.size, a.size, r};
    store->clear_cache();
    store->reset_tiles_read();
    t0 = std::chrono::steady_clock::now();
    reconstruct_roi(*store, part, q);
    roi_ms.push_back(seconds_since(t0) * 1e3);
    tiles += store->tiles_read();
    store->clear_cache();
    t0 = std::chrono::steady_clock::now();
    reconstruct_roi(*store, part, q, context);
    roi_ctx_ms.push_back(seconds_since(t0) * 1e3);
  }
  std::printf(
      "{\"store\": \"%s\", \"codec\": \"%s\", \"transform\": \"%s\", \"window\": \"%dx%d at level %d -> %dx%d at level %d\", "
      "\"roi_ms\": %.3f, \"roi_from_context_ms\": %.3f, \"context_ms\": %.3f, \"decode_mpix_s\": %.1f, "
      "\"tiles_per_window\": %.1f, \"windows\": %d, \"threads\": %d%s}\n",
      shown.c_str(), store_codec_name(h.codec), transform_kind_name(h.transform), a.size, a.size, d, a.size << r,
      a.size << r, d - r, median(roi_ms), median(roi_ctx_ms), median(ctx_ms),
      static_cast<double>(plane.size()) * C / 1e6 / decode_s, static_cast<double>(tiles) / a.windows, a.windows,
      hardware_threads(), remote ? (remote_json + totals_json()).c_str() : "");
}

}  // namespace

void add_bench(CLI::App& app) {
  auto* bench = app.add_subcommand("bench", "Benchmarks");
  bench->require_subcommand(1);
  auto* t = bench->add_subcommand("transform", "Time decomposition, reconstruction and ROI reconstruction in memory (JSON)");
  auto a = std::make_shared<BenchArgs>();
  t->add_option("--width", a->width, "Image width (default 4096)")->required()->check(CLI::Range(16, 1 << 16));
  t->add_option("--height", a->height, "Image height (default 4096)")->required()->check(CLI::Range(16, 1 << 16));
  t->add_option("--levels", a->levels, "Levels (default 5)")->check(CLI::Range(1, 30));
  t->add_option("--filter", a->filter, "Filter set (default short-quadratic)");
  t->add_option("--threads", a->threads, "Threads (default: all cores)")->check(CLI::Range(1, 1024));
  t->add_option("--roi-windows", a->roi_windows, "Random windows timed for roi_us (default 300)")->check(CLI::Range(1, 1000000));
  t->callback([a] { run_transform_bench(*a); });
  auto* st = bench->add_subcommand(
      "store",
      "Time reads from a store as the viewer makes them (JSON): random windows of --size at --context-level "
      "reconstructed --levels up, and the context, each with an empty tile cache; and decode MPix/s");
  auto sa = std::make_shared<StoreBenchArgs>();
  st->add_option("STORE", sa->store, "Store (.lws or .exr), or a URL of a .lws: then \"remote\" gives the requests, "
                 "bytes and waves of the open, a cold window, its neighbour and a prefetched slice step, and "
                 "requests/bytes/waves/max_in_flight/retries total those of the timed reads")->required();
  add_request_flags(st);
  st->add_option("--context-level", sa->context_level, "Level D of the windows and the context")->required();
  st->add_option("--levels", sa->levels_up, "Levels R each window is reconstructed up (result (size*2^R)^2 at D-R)")
      ->required();
  st->add_option("--size", sa->size, "Window side in level-D samples (default 32)")->check(CLI::Range(1, 1 << 20));
  st->add_option("--slice", sa->slice, "Dataset slice (default 0)");
  st->add_option("--windows", sa->windows, "Random windows timed (default 50)")->check(CLI::Range(1, 1000000));
  st->callback([sa] { run_store_bench(*sa); });
}

}  // namespace lw::cli
