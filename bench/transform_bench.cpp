// Google Benchmark timings of the engine's pieces, per filter set:
// 2D decompose / reconstruct of a 2048x2048 float32 image, and a 32x32
// query window reconstructed 4 levels up.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "wavelet/balanced_transform.h"
#include "wavelet/roi.h"

namespace {

const char* kFilters[] = {"haar", "short-quadratic", "bior2.2", "cubic-inverse-powers", "d4"};
constexpr int kSide = 2048, kLevels = 5;

std::vector<float> image() {
  std::mt19937 rng(1);
  std::vector<float> v(static_cast<size_t>(kSide) * kSide);
  for (float& x : v) x = static_cast<float>(rng() % 256);
  return v;
}

void BM_Decompose(benchmark::State& st) {
  const lw::BalancedScheme& s = lw::BalancedScheme::of(kFilters[st.range(0)]);
  const std::vector<float> orig = image();
  std::vector<float> work = orig;
  lw::BalancedTransform2D<float> t(s, {1});
  for (auto _ : st) {
    st.PauseTiming();
    work = orig;
    st.ResumeTiming();
    t.decompose({work.data(), kSide, kSide, kSide}, kLevels);
  }
  st.SetLabel(kFilters[st.range(0)]);
  st.counters["MPix/s"] = benchmark::Counter(double(kSide) * kSide, benchmark::Counter::kIsIterationInvariantRate) ;
}

void BM_Reconstruct(benchmark::State& st) {
  const lw::BalancedScheme& s = lw::BalancedScheme::of(kFilters[st.range(0)]);
  std::vector<float> tr = image();
  lw::BalancedTransform2D<float> t(s, {1});
  t.decompose({tr.data(), kSide, kSide, kSide}, kLevels);
  std::vector<float> work = tr;
  for (auto _ : st) {
    st.PauseTiming();
    work = tr;
    st.ResumeTiming();
    t.reconstruct({work.data(), kSide, kSide, kSide}, kLevels);
  }
  st.SetLabel(kFilters[st.range(0)]);
  st.counters["MPix/s"] = benchmark::Counter(double(kSide) * kSide, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Roi32Up4(benchmark::State& st) {
  const lw::BalancedScheme& s = lw::BalancedScheme::of(kFilters[st.range(0)]);
  std::vector<float> tr = image();
  lw::balanced_decompose<float>({tr.data(), kSide, kSide, kSide}, s, kLevels);
  lw::PlaneSource<float> src({tr.data(), kSide, kSide, kSide});
  lw::RoiReconstructor<float> roi(s, kSide, kSide, kLevels);
  std::vector<float> out(512 * 512);
  int i = 0;
  for (auto _ : st) {
    roi.reconstruct(src, {kLevels, (i * 7) % 32, (i * 3) % 32, 32, 32, 4}, {out.data(), 512, 512, 512});
    ++i;
  }
  st.SetLabel(kFilters[st.range(0)]);
}

BENCHMARK(BM_Decompose)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Reconstruct)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Roi32Up4)->DenseRange(0, 4)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
