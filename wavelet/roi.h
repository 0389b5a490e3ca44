// Region-of-interest reconstruction (Hasan et al. section 6): a query window
// at context level d, reconstructed r levels up from only the coarse and
// detail samples it depends on. Asked level by level, as libvips asks an
// operation for the input region an output region needs; the full
// reconstruction is just the window that covers everything, and the same
// kernels compute both, so a window equals the crop of the full result.
#pragma once
#include <cstddef>
#include <vector>

#include "wavelet/kernel_of.h"
#include "wavelet/plane.h"
#include "wavelet/scratch.h"

namespace lw {

struct RoiRequest {
  int level = 0;              // d: the level the window's coordinates refer to
  int x = 0, y = 0;           // top-left corner, in level-d samples
  int width = 32, height = 32;
  int levels_up = 0;          // r <= d; result: (width << r) x (height << r) at level d - r
};

// Where a reconstruction reads the transform from: any rectangle of the
// Figure-1 layout (in memory, or tiles of a store).
template <class T>
class CoefficientSource {
 public:
  virtual ~CoefficientSource() = default;
  virtual void read(const Rect& r, T* dst, std::ptrdiff_t dst_stride) const = 0;
};

template <class T>
class PlaneSource : public CoefficientSource<T> {
 public:
  explicit PlaneSource(PlaneView<const T> plane) : plane_(plane) {}
  void read(const Rect& r, T* dst, std::ptrdiff_t dst_stride) const override;

 private:
  PlaneView<const T> plane_;
};

// Caches kernels and buffers for the repeated requests of a viewer.
template <class T>
class RoiReconstructor {
 public:
  // Geometry of the transform: padded width x height, `levels` levels.
  RoiReconstructor(const BalancedScheme& scheme, int width, int height, int levels);

  // out: (width << r) x (height << r). Rebuilds the level-d window from the
  // coarsest level.
  void reconstruct(const CoefficientSource<T>& src, const RoiRequest& req, PlaneView<T> out);
  // Same, taking the level-d samples from `context`, the level-d
  // approximation ((W >> d) x (H >> d)) a viewer already shows.
  void reconstruct(const CoefficientSource<T>& src, const RoiRequest& req, PlaneView<const T> context,
                   PlaneView<T> out);

  // The rectangle of the level-d context that reconstruct(src, req, context,
  // out) reads.
  Rect context_rect(const RoiRequest& req) const { return plan(req, req.level).back(); }

  // The transform rectangles a request reads, coarsest first.
  std::vector<Rect> footprint(const RoiRequest& req, bool with_context) const;

  // Throws WaveletError unless the request fits this transform.
  void check(const RoiRequest& req) const;

 private:
  std::vector<Rect> plan(const RoiRequest& req, int top) const;  // rect per level t..top
  void run(const CoefficientSource<T>& src, const RoiRequest& req, int top, PlaneView<T> out);

  const BalancedScheme* scheme_;
  int width_, height_, levels_;
  std::vector<KernelFor<T>> kernels_;
  // Each written whole before it is read.
  UninitializedVector<T> cur_, next_, detail_, half_;
};

}  // namespace lw
