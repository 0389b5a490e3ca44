// The balanced wavelet transform of lines, images and volumes (Hasan et al.
// section 5 and Figure 1). Each level decomposes the current coarse image
// heightwise, then the heightwise-coarse half widthwise, so a W x H image's
// transform is again W x H (see plane.h for the layout). W and H must be
// divisible by 2^levels: pad first (padding.h) for other sizes. Float and
// double run the filter bank; int32 its reversible lifting form (exact).
#pragma once
#include <memory>
#include <vector>

#include "wavelet/kernel_of.h"
#include "wavelet/plane.h"

namespace lw {

struct TransformOptions {
  int threads = 0;  // 0: all cores
};

// Caches the per-level kernels and one scratch plane for repeated calls.
template <class T>
class BalancedTransform2D {
 public:
  explicit BalancedTransform2D(const BalancedScheme& scheme, TransformOptions options = {});

  // In place: the image becomes its `levels`-level balanced transform.
  void decompose(PlaneView<T> plane, int levels);
  // In place, from a `levels`-level transform down to level `to_level`:
  // afterwards the top-left (W >> to_level) x (H >> to_level) holds the
  // approximation at that level (0: the image itself).
  void reconstruct(PlaneView<T> plane, int levels, int to_level = 0);

  // One level: `region` is the level-(k-1) coarse image (its width and
  // height even), decomposed as level k / reconstructed from level k.
  void decompose_level(PlaneView<T> region, int k);
  void reconstruct_level(PlaneView<T> region, int k);

  const BalancedScheme& scheme() const { return *scheme_; }
  const KernelFor<T>& kernel(int level) const { return kernels_[(level % 2 == 1) ? 0 : 1]; }

 private:
  PlaneView<T> scratch(int w, int h);

  const BalancedScheme* scheme_;
  TransformOptions options_;
  std::vector<KernelFor<T>> kernels_;
  struct FreeDeleter {
    void operator()(T* p) const;
  };
  std::unique_ptr<T, FreeDeleter> scratch_;
  size_t scratch_size_ = 0;
};

template <class T>
void balanced_decompose(PlaneView<T> plane, const BalancedScheme& scheme, int levels,
                        TransformOptions options = {});
template <class T>
void balanced_reconstruct(PlaneView<T> plane, const BalancedScheme& scheme, int levels,
                          int to_level = 0, TransformOptions options = {});

// 1D: line[0..n) becomes [C^L | D^L | D^(L-1) | ... | D^1] (coarsest first,
// as in the primer: [9 7 3 5] -> [6 | 2 | 1 -1] with Haar).
template <class T>
void balanced_decompose_1d(T* line, int n, const BalancedScheme& scheme, int levels);
template <class T>
void balanced_reconstruct_1d(T* line, int n, const BalancedScheme& scheme, int levels);

// 3D: `volume` is depth slices of width x height, slice after slice. Each
// level transforms every slice as in 2D; with `depthwise` it then also
// decomposes the (width, height)-coarse block along the slices, whose
// detail goes to slices [D >> k, D >> (k-1)). Without it the slices stay
// independent (as the seed's prototype does).
template <class T>
void balanced_decompose_3d(T* volume, int width, int height, int depth, const BalancedScheme& scheme,
                           int levels, bool depthwise, TransformOptions options = {});
template <class T>
void balanced_reconstruct_3d(T* volume, int width, int height, int depth, const BalancedScheme& scheme,
                             int levels, bool depthwise, TransformOptions options = {});

}  // namespace lw
