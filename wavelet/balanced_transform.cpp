#include "wavelet/balanced_transform.h"

#include <sys/mman.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <new>
#include <type_traits>

#include "wavelet/error.h"
#include "wavelet/parallel.h"
#include "wavelet/sizing.h"

namespace lw {
namespace {
// Below this many samples a level is faster on one thread than the cost of
// waking the others (a few tens of microseconds per pass).
constexpr long long kParallelMin = 1 << 18;

int level_threads(int w, int h, int threads) {
  return static_cast<long long>(w) * h < kParallelMin ? 1 : threads;
}

template <class T>
void copy_rows(PlaneView<T> dst, PlaneView<T> src, int y0, int y1, int threads) {
  parallel_for(y1 - y0, threads, [&](int b, int e) {
    for (int y = y0 + b; y < y0 + e; ++y) std::memcpy(dst.row(y), src.row(y), sizeof(T) * src.width);
  });
}
}  // namespace

template <class T>
BalancedTransform2D<T>::BalancedTransform2D(const BalancedScheme& scheme, TransformOptions options)
    : scheme_(&scheme), options_(options) {
  kernels_.emplace_back(scheme.filters(), scheme.level(1));
  kernels_.emplace_back(scheme.filters(), scheme.level(2));
}

template <class T>
void BalancedTransform2D<T>::FreeDeleter::operator()(T* p) const {
  std::free(p);
}

template <class T>
PlaneView<T> BalancedTransform2D<T>::scratch(int w, int h) {
  const size_t need = static_cast<size_t>(w) * h;
  if (need > scratch_size_) {
    // 2 MiB aligned and advised for huge pages: first writes to fresh 4 KiB
    // pages are what a one-shot transform pays for most on these machines.
    constexpr size_t kHuge = 2u << 20;
    const size_t bytes = (need * sizeof(T) + kHuge - 1) / kHuge * kHuge;
    scratch_.reset(static_cast<T*>(std::aligned_alloc(kHuge, bytes)));
    if (!scratch_) throw std::bad_alloc();
    madvise(scratch_.get(), bytes, MADV_HUGEPAGE);
    scratch_size_ = need;
  }
  return {scratch_.get(), w, w, h};
}

template <class T>
void BalancedTransform2D<T>::decompose_level(PlaneView<T> r, int k) {
  const KernelFor<T>& kern = kernel(k);
  const int w = r.width, h = r.height, nw = w / 2, nh = h / 2;
  const int threads = level_threads(w, h, options_.threads);
  PlaneView<T> s = scratch(w, h);
  // Heightwise: coarse rows to the scratch's top half, details to its bottom.
  if constexpr (std::is_same_v<T, int32_t>) {
    // Lifting steps run one after another over all rows: threads take columns.
    parallel_for(w, threads, [&](int b, int e) {
      kern.analyze_rows(r.data + b, r.stride, nh, e - b, s.data + b, s.stride, s.row(nh) + b, s.stride);
    });
  } else {
    // Threads take bands of whole output rows: each reads a few consecutive
    // full input rows, which the caches and the prefetcher like best.
    parallel_for(nh, threads, [&](int b, int e) {
      kern.analyze_rows(r.data, r.stride, nh, w, s.data, s.stride, s.row(nh), s.stride, b, e);
    });
  }
  // Widthwise on the heightwise-coarse half, back into the plane.
  parallel_for(nh, threads, [&](int b, int e) {
    for (int y = b; y < e; ++y) kern.analyze_line(s.row(y), nw, r.row(y), r.row(y) + nw);
  });
  copy_rows(r, s, nh, h, threads);
}

template <class T>
void BalancedTransform2D<T>::reconstruct_level(PlaneView<T> r, int k) {
  const KernelFor<T>& kern = kernel(k);
  const int w = r.width, h = r.height, nw = w / 2, nh = h / 2;
  const int threads = level_threads(w, h, options_.threads);
  PlaneView<T> s = scratch(w, h);
  parallel_for(nh, threads, [&](int b, int e) {
    for (int y = b; y < e; ++y) kern.synthesize_line(r.row(y), r.row(y) + nw, 0, nw, nw, 0, w, s.row(y));
  });
  copy_rows(s, r, nh, h, threads);
  parallel_for(h, threads, [&](int b, int e) {
    kern.synthesize_rows(s.data, s.stride, s.row(nh), s.stride, 0, nh, nh, b, e, w, r.row(b), r.stride);
  });
}

template <class T>
void BalancedTransform2D<T>::decompose(PlaneView<T> plane, int levels) {
  check_levels(plane.width, plane.height, levels, *scheme_, "decompose");
  for (int k = 1; k <= levels; ++k)
    decompose_level(plane.sub(0, 0, plane.width >> (k - 1), plane.height >> (k - 1)), k);
}

template <class T>
void BalancedTransform2D<T>::reconstruct(PlaneView<T> plane, int levels, int to_level) {
  check_levels(plane.width, plane.height, levels, *scheme_, "reconstruct");
  if (to_level < 0 || to_level > levels)
    throw WaveletError("reconstruct", "level " + std::to_string(to_level) + " is outside 0.." +
                                          std::to_string(levels));
  for (int k = levels; k > to_level; --k)
    reconstruct_level(plane.sub(0, 0, plane.width >> (k - 1), plane.height >> (k - 1)), k);
}

template <class T>
void balanced_decompose(PlaneView<T> plane, const BalancedScheme& scheme, int levels, TransformOptions o) {
  BalancedTransform2D<T>(scheme, o).decompose(plane, levels);
}

template <class T>
void balanced_reconstruct(PlaneView<T> plane, const BalancedScheme& scheme, int levels, int to_level,
                          TransformOptions o) {
  BalancedTransform2D<T>(scheme, o).reconstruct(plane, levels, to_level);
}

// --- 1D ---

template <class T>
void balanced_decompose_1d(T* line, int n, const BalancedScheme& scheme, int levels) {
  check_levels_1d(n, levels, scheme, "decompose");
  std::vector<T> tmp(n);
  for (int k = 1; k <= levels; ++k) {
    const int len = n >> (k - 1);
    KernelFor<T>(scheme.filters(), scheme.level(k)).analyze_line(line, len / 2, tmp.data(), tmp.data() + len / 2);
    std::memcpy(line, tmp.data(), sizeof(T) * len);
  }
}

template <class T>
void balanced_reconstruct_1d(T* line, int n, const BalancedScheme& scheme, int levels) {
  check_levels_1d(n, levels, scheme, "reconstruct");
  std::vector<T> tmp(n);
  for (int k = levels; k >= 1; --k) {
    const int len = n >> (k - 1), h = len / 2;
    KernelFor<T>(scheme.filters(), scheme.level(k)).synthesize_line(line, line + h, 0, h, h, 0, len, tmp.data());
    std::memcpy(line, tmp.data(), sizeof(T) * len);
  }
}

// --- 3D ---

namespace {
// Depthwise step on the block x < w, y < h, z < dz of a volume, in place.
template <class T>
void depth_step(T* vol, int width, int height, int w, int h, int dz, const KernelFor<T>& kern,
                bool forward, int threads) {
  const std::ptrdiff_t slice = static_cast<std::ptrdiff_t>(width) * height;
  const int nd = dz / 2;
  parallel_for(h, threads, [&](int b, int e) {
    std::vector<T> tmp(static_cast<size_t>(dz) * w);
    for (int y = b; y < e; ++y) {
      T* base = vol + static_cast<std::ptrdiff_t>(y) * width;
      if (forward) {
        kern.analyze_rows(base, slice, nd, w, tmp.data(), w, tmp.data() + static_cast<size_t>(nd) * w, w);
      } else {
        kern.synthesize_rows(base, slice, base + nd * slice, slice, 0, nd, nd, 0, dz, w, tmp.data(), w);
      }
      for (int z = 0; z < dz; ++z) std::memcpy(base + z * slice, tmp.data() + static_cast<size_t>(z) * w, sizeof(T) * w);
    }
  });
}
}  // namespace

template <class T>
void balanced_decompose_3d(T* vol, int width, int height, int depth, const BalancedScheme& scheme, int levels,
                           bool depthwise, TransformOptions o) {
  check_levels(width, height, levels, scheme, "decompose");
  if (depthwise) check_levels_1d(depth, levels, scheme, "decompose (depthwise)");
  BalancedTransform2D<T> t2(scheme, o);
  const std::ptrdiff_t slice = static_cast<std::ptrdiff_t>(width) * height;
  for (int k = 1; k <= levels; ++k) {
    const int w = width >> (k - 1), h = height >> (k - 1);
    const int dz = depthwise ? depth >> (k - 1) : depth;
    for (int z = 0; z < dz; ++z) t2.decompose_level({vol + z * slice, width, w, h}, k);
    if (depthwise) depth_step(vol, width, height, w / 2, h / 2, dz, t2.kernel(k), true, o.threads);
  }
}

template <class T>
void balanced_reconstruct_3d(T* vol, int width, int height, int depth, const BalancedScheme& scheme, int levels,
                             bool depthwise, TransformOptions o) {
  check_levels(width, height, levels, scheme, "reconstruct");
  if (depthwise) check_levels_1d(depth, levels, scheme, "reconstruct (depthwise)");
  BalancedTransform2D<T> t2(scheme, o);
  const std::ptrdiff_t slice = static_cast<std::ptrdiff_t>(width) * height;
  for (int k = levels; k >= 1; --k) {
    const int w = width >> (k - 1), h = height >> (k - 1);
    const int dz = depthwise ? depth >> (k - 1) : depth;
    if (depthwise) depth_step(vol, width, height, w / 2, h / 2, dz, t2.kernel(k), false, o.threads);
    for (int z = 0; z < dz; ++z) t2.reconstruct_level({vol + z * slice, width, w, h}, k);
  }
}

#define LW_INSTANTIATE(T)                                                                              \
  template class BalancedTransform2D<T>;                                                              \
  template void balanced_decompose<T>(PlaneView<T>, const BalancedScheme&, int, TransformOptions);     \
  template void balanced_reconstruct<T>(PlaneView<T>, const BalancedScheme&, int, int, TransformOptions); \
  template void balanced_decompose_1d<T>(T*, int, const BalancedScheme&, int);                         \
  template void balanced_reconstruct_1d<T>(T*, int, const BalancedScheme&, int);                       \
  template void balanced_decompose_3d<T>(T*, int, int, int, const BalancedScheme&, int, bool, TransformOptions); \
  template void balanced_reconstruct_3d<T>(T*, int, int, int, const BalancedScheme&, int, bool, TransformOptions);
LW_INSTANTIATE(float)
LW_INSTANTIATE(double)
LW_INSTANTIATE(int32_t)
#undef LW_INSTANTIATE

}  // namespace lw
