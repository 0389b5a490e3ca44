// Multiresolution curves: the decomposition by the banded solve of
// [P^j | Q^j] is linear in the number of control points (the primer, part 2
// section 3.4). Google Benchmark fits the complexity:
//   build/bench/curve_bench --benchmark_filter=Decompose
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "curves/bspline_wavelets.h"

using namespace lw::curves;

namespace {

// Every level from J down to 0 of a random cubic curve's x coordinates.
void BM_Decompose(benchmark::State& state) {
  const int levels = static_cast<int>(state.range(0));
  std::vector<LevelFilterBank> banks;
  for (int j = 1; j <= levels; ++j) banks.emplace_back(3, j);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> fine(function_count(3, levels));
  for (double& v : fine) v = u(rng);
  std::vector<double> c, d, next;
  for (auto _ : state) {
    c = fine;
    for (int j = levels; j >= 1; --j) {
      banks[j - 1].decompose(c, &next, &d);
      c.swap(next);
    }
    benchmark::DoNotOptimize(c.data());
  }
  state.SetComplexityN(static_cast<int64_t>(fine.size()));
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(fine.size()));
}
BENCHMARK(BM_Decompose)->DenseRange(8, 18, 2)->Complexity(benchmark::oN);

// Deriving P^j, Q^j and the banded factorization of one level (also linear).
void BM_FilterBankSetup(benchmark::State& state) {
  const int j = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(LevelFilterBank(3, j).fine_count());
  state.SetComplexityN(function_count(3, j));
}
BENCHMARK(BM_FilterBankSetup)->DenseRange(8, 16, 2)->Complexity(benchmark::oN);

}  // namespace

BENCHMARK_MAIN();
