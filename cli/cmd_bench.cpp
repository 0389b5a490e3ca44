// `lenswave bench transform`: in-memory timings as one JSON object.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "cli/commands.h"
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

}  // namespace

void add_bench(CLI::App& app) {
  auto* bench = app.add_subcommand("bench", "Benchmarks");
  bench->require_subcommand(1);
  auto* t = bench->add_subcommand("transform", "Time decomposition, reconstruction and ROI reconstruction in memory (JSON)");
  auto a = std::make_shared<BenchArgs>();
  t->add_option("--width", a->width, "Image width (default 4096)")->required();
  t->add_option("--height", a->height, "Image height (default 4096)")->required();
  t->add_option("--levels", a->levels, "Levels (default 5)");
  t->add_option("--filter", a->filter, "Filter set (default short-quadratic)");
  t->add_option("--threads", a->threads, "Threads (default: all cores)");
  t->add_option("--roi-windows", a->roi_windows, "Random windows timed for roi_us (default 300)");
  t->callback([a] { run_transform_bench(*a); });
}

}  // namespace lw::cli
