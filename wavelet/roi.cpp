#include "wavelet/roi.h"

#include <cstring>
#include <string>

#include "wavelet/error.h"
#include "wavelet/sizing.h"

namespace lw {

template <class T>
void PlaneSource<T>::read(const Rect& r, T* dst, std::ptrdiff_t dst_stride) const {
  LW_ASSERT(r.x >= 0 && r.y >= 0 && r.x + r.width <= plane_.width && r.y + r.height <= plane_.height);
  for (int y = 0; y < r.height; ++y)
    std::memcpy(dst + y * dst_stride, plane_.row(r.y + y) + r.x, sizeof(T) * r.width);
}

template <class T>
RoiReconstructor<T>::RoiReconstructor(const BalancedScheme& scheme, int width, int height, int levels)
    : scheme_(&scheme), width_(width), height_(height), levels_(levels) {
  check_levels(width, height, levels, scheme, "roi");
  kernels_.emplace_back(scheme.filters(), scheme.level(1));
  kernels_.emplace_back(scheme.filters(), scheme.level(2));
}

template <class T>
void RoiReconstructor<T>::check(const RoiRequest& q) const {
  const auto fail = [](const std::string& why) { throw WaveletError("roi", why); };
  if (q.level < 0 || q.level > levels_)
    fail("context level " + std::to_string(q.level) + " is outside 0.." + std::to_string(levels_));
  if (q.levels_up < 0 || q.levels_up > q.level)
    fail("levels up " + std::to_string(q.levels_up) + " must be within 0.." + std::to_string(q.level) +
         " (the context level)");
  const int w = width_ >> q.level, h = height_ >> q.level;
  if (q.width <= 0 || q.height <= 0 || q.x < 0 || q.y < 0 || q.x > w - q.width || q.y > h - q.height)
    fail("window " + std::to_string(q.width) + "x" + std::to_string(q.height) + " at " + std::to_string(q.x) +
         "," + std::to_string(q.y) + " is not inside the " + std::to_string(w) + "x" + std::to_string(h) +
         " image of level " + std::to_string(q.level));
}

template <class T>
std::vector<Rect> RoiReconstructor<T>::plan(const RoiRequest& q, int top) const {
  const int t = q.level - q.levels_up;
  std::vector<Rect> rects(top - t + 1);
  rects[0] = {q.x << q.levels_up, q.y << q.levels_up, q.width << q.levels_up, q.height << q.levels_up};
  for (int k = t + 1; k <= top; ++k) {
    const Rect& f = rects[k - 1 - t];
    const KernelFor<T>& kern = kernels_[(k % 2 == 1) ? 0 : 1];
    int x0, x1, y0, y1;
    kern.needed(width_ >> k, f.x, f.x + f.width, &x0, &x1);
    kern.needed(height_ >> k, f.y, f.y + f.height, &y0, &y1);
    rects[k - t] = {x0, y0, x1 - x0, y1 - y0};
  }
  return rects;
}

template <class T>
std::vector<Rect> RoiReconstructor<T>::footprint(const RoiRequest& q, bool with_context) const {
  check(q);
  const int top = with_context ? q.level : levels_;
  const int t = q.level - q.levels_up;
  const std::vector<Rect> rects = plan(q, top);
  std::vector<Rect> out;
  if (!with_context) out.push_back(rects.back());
  for (int k = top; k > t; --k) {
    const Rect& c = rects[k - t];
    const Rect& f = rects[k - 1 - t];
    out.push_back({(width_ >> k) + c.x, c.y, c.width, c.height});   // k.2 (widthwise)
    out.push_back({f.x, (height_ >> k) + c.y, f.width, c.height});  // k.1 (heightwise)
  }
  return out;
}

template <class T>
void RoiReconstructor<T>::run(const CoefficientSource<T>& src, const RoiRequest& q, int top, PlaneView<T> out) {
  const int t = q.level - q.levels_up;
  const std::vector<Rect> rects = plan(q, top);
  // cur_ holds rects[k - t] at level k, densely (stride = its width).
  for (int k = top; k > t; --k) {
    const KernelFor<T>& kern = kernels_[(k % 2 == 1) ? 0 : 1];
    const Rect& c = rects[k - t];
    const Rect& f = rects[k - 1 - t];
    const int wk = width_ >> k, hk = height_ >> k;
    // Widthwise: rows c.y.. of the heightwise-coarse half, columns f.x..
    detail_.resize(static_cast<size_t>(c.width) * c.height);
    src.read({wk + c.x, c.y, c.width, c.height}, detail_.data(), c.width);
    half_.resize(static_cast<size_t>(f.width) * c.height);
    for (int y = 0; y < c.height; ++y)
      kern.synthesize_line(cur_.data() + static_cast<size_t>(y) * c.width, detail_.data() + static_cast<size_t>(y) * c.width,
                           c.x, c.width, wk, f.x, f.x + f.width, half_.data() + static_cast<size_t>(y) * f.width);
    // Heightwise: with the k.1 details below it.
    detail_.resize(static_cast<size_t>(f.width) * c.height);
    src.read({f.x, hk + c.y, f.width, c.height}, detail_.data(), f.width);
    next_.resize(static_cast<size_t>(f.width) * f.height);
    kern.synthesize_rows(half_.data(), f.width, detail_.data(), f.width, c.y, c.height, hk, f.y, f.y + f.height,
                         f.width, next_.data(), f.width);
    cur_.swap(next_);
  }
  const Rect& r = rects[0];
  for (int y = 0; y < r.height; ++y)
    std::memcpy(out.row(y), cur_.data() + static_cast<size_t>(y) * r.width, sizeof(T) * r.width);
}

template <class T>
void RoiReconstructor<T>::reconstruct(const CoefficientSource<T>& src, const RoiRequest& q, PlaneView<T> out) {
  check(q);
  LW_ASSERT(out.width == q.width << q.levels_up && out.height == q.height << q.levels_up);
  const Rect top = plan(q, levels_).back();
  cur_.resize(static_cast<size_t>(top.width) * top.height);
  src.read(top, cur_.data(), top.width);  // level-L coarse image: the top-left corner
  run(src, q, levels_, out);
}

template <class T>
void RoiReconstructor<T>::reconstruct(const CoefficientSource<T>& src, const RoiRequest& q,
                                      PlaneView<const T> context, PlaneView<T> out) {
  check(q);
  LW_ASSERT(out.width == q.width << q.levels_up && out.height == q.height << q.levels_up);
  if (context.width != width_ >> q.level || context.height != height_ >> q.level)
    throw WaveletError("roi", "context image is not the size of level " + std::to_string(q.level));
  const Rect top = plan(q, q.level).back();
  cur_.resize(static_cast<size_t>(top.width) * top.height);
  for (int y = 0; y < top.height; ++y)
    std::memcpy(cur_.data() + static_cast<size_t>(y) * top.width, context.row(top.y + y) + top.x,
                sizeof(T) * top.width);
  run(src, q, q.level, out);
}

template class PlaneSource<float>;
template class PlaneSource<double>;
template class PlaneSource<int32_t>;
template class RoiReconstructor<float>;
template class RoiReconstructor<double>;
template class RoiReconstructor<int32_t>;

}  // namespace lw
