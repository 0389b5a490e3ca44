// Which engine a sample type runs through: float and double samples use the
// balanced filter bank (line_kernels.h), int32 samples its reversible
// lifting form (lifting_kernels.h). Both have the same interface, so the 2D,
// 3D and ROI code is written once.
#pragma once
#include <cstdint>

#include "wavelet/line_kernels.h"
#include "wavelet/lifting_kernels.h"

namespace lw {

template <class T>
struct KernelOf {
  using type = LineKernel<T>;
};
template <>
struct KernelOf<int32_t> {
  using type = IntegerLineKernel;
};
template <class T>
using KernelFor = typename KernelOf<T>::type;

}  // namespace lw
