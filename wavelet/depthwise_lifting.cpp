#include "wavelet/depthwise_lifting.h"

#include <algorithm>
#include <cstdint>
#include <cstring>

#include "wavelet/error.h"
#include "wavelet/kernel_of.h"
#include "wavelet/parallel.h"
#include "wavelet/sizing.h"

namespace lw {

namespace {
bool levels_fit(int n, int levels, const BalancedScheme& scheme) {
  try {
    check_levels_1d(n, levels, scheme, "depthwise");
    return true;
  } catch (const WaveletError&) {
    return false;
  }
}

// Columns of `size` samples split across threads: each chunk runs the
// whole group's rows of its columns (the kernels take any row stride).
constexpr std::ptrdiff_t kChunk = 4096;
}  // namespace

DepthGroup depth_group(int slice, int slices, int levels, const BalancedScheme& scheme) {
  const int g = 1 << levels;
  DepthGroup d;
  d.first = slice / g * g;
  d.count = std::min(g, slices - d.first);
  d.levels = levels;
  while (d.levels > 0 && !levels_fit(d.count, d.levels, scheme)) --d.levels;
  return d;
}

std::vector<DepthGroup> depth_groups(int slices, int levels, const BalancedScheme& scheme) {
  std::vector<DepthGroup> out;
  for (int z = 0; z < slices; z += 1 << levels) out.push_back(depth_group(z, slices, levels, scheme));
  return out;
}

template <class T>
void depth_decompose(T* planes, std::ptrdiff_t stride, std::ptrdiff_t size, int count, const BalancedScheme& scheme,
                     int levels, int threads) {
  check_levels_1d(count, levels, scheme, "decompose (depthwise)");
  const int chunks = static_cast<int>((size + kChunk - 1) / kChunk);
  parallel_for(chunks, threads, [&](int b, int e) {
    std::vector<T> tmp(static_cast<size_t>(count) * kChunk);
    for (int ch = b; ch < e; ++ch) {
      const std::ptrdiff_t x0 = ch * kChunk;
      const int w = static_cast<int>(std::min(kChunk, size - x0));
      for (int k = 1; k <= levels; ++k) {
        const int len = count >> (k - 1), nd = len / 2;
        const KernelFor<T> kern(scheme.filters(), scheme.level(k));
        kern.analyze_rows(planes + x0, stride, nd, w, tmp.data(), w, tmp.data() + static_cast<size_t>(nd) * w, w);
        for (int z = 0; z < len; ++z)
          std::memcpy(planes + z * stride + x0, tmp.data() + static_cast<size_t>(z) * w, sizeof(T) * w);
      }
    }
  });
}

template <class T>
void depth_reconstruct(T* planes, std::ptrdiff_t stride, std::ptrdiff_t size, int count, const BalancedScheme& scheme,
                       int levels, int threads) {
  check_levels_1d(count, levels, scheme, "reconstruct (depthwise)");
  const int chunks = static_cast<int>((size + kChunk - 1) / kChunk);
  parallel_for(chunks, threads, [&](int b, int e) {
    std::vector<T> tmp(static_cast<size_t>(count) * kChunk);
    for (int ch = b; ch < e; ++ch) {
      const std::ptrdiff_t x0 = ch * kChunk;
      const int w = static_cast<int>(std::min(kChunk, size - x0));
      for (int k = levels; k >= 1; --k) {
        const int len = count >> (k - 1), nd = len / 2;
        const KernelFor<T> kern(scheme.filters(), scheme.level(k));
        T* base = planes + x0;
        kern.synthesize_rows(base, stride, base + nd * stride, stride, 0, nd, nd, 0, len, w, tmp.data(), w);
        for (int z = 0; z < len; ++z)
          std::memcpy(planes + z * stride + x0, tmp.data() + static_cast<size_t>(z) * w, sizeof(T) * w);
      }
    }
  });
}

std::vector<int> depth_cone(int z, int count, const BalancedScheme& scheme, int levels) {
  check_levels_1d(count, levels, scheme, "depthwise slice");
  if (z < 0 || z >= count) throw WaveletError("depthwise slice", "slice outside the group");
  std::vector<int> out;
  int j0 = z, j1 = z + 1;  // fine samples wanted at the current level
  for (int k = 1; k <= levels; ++k) {
    const int len = count >> (k - 1), nd = len / 2;
    int lo = 0, hi = 0;
    KernelFor<int32_t>(scheme.filters(), scheme.level(k)).needed(nd, j0, j1, &lo, &hi);
    lo = std::max(lo, 0);
    hi = std::min(hi, nd);
    for (int i = lo; i < hi; ++i) out.push_back(nd + i);  // level k's detail
    j0 = lo;
    j1 = hi;
  }
  for (int i = j0; i < j1; ++i) out.push_back(i);  // the coarsest level's coarse
  std::sort(out.begin(), out.end());
  return out;
}

#define LW_INSTANTIATE(T)                                                                            \
  template void depth_decompose<T>(T*, std::ptrdiff_t, std::ptrdiff_t, int, const BalancedScheme&, int, int); \
  template void depth_reconstruct<T>(T*, std::ptrdiff_t, std::ptrdiff_t, int, const BalancedScheme&, int, int);
LW_INSTANTIATE(float)
LW_INSTANTIATE(double)
LW_INSTANTIATE(int32_t)
#undef LW_INSTANTIATE

}  // namespace lw
