#include "wavelet/layout_rows.h"

#include <algorithm>
#include <cstring>
#include <string>

#include "wavelet/error.h"
#include "wavelet/sizing.h"

namespace lw {

template <class T>
LayoutRowReconstructor<T>::LayoutRowReconstructor(const BalancedScheme& scheme, Layout layout, int width, int height,
                                                  int levels)
    : layout_(layout), width_(width), height_(height), levels_(levels) {
  if (layout != Layout::kStandard && layout != Layout::kNonstandard)
    throw WaveletError("layout rows", std::string("not a standard or nonstandard layout: ") + layout_name(layout));
  check_levels(width, height, levels, scheme, "layout rows");
  kernels_.emplace_back(scheme.filters(), scheme.level(1));
  kernels_.emplace_back(scheme.filters(), scheme.level(2));
}

template <class T>
void LayoutRowReconstructor<T>::check(int level, int y0, int rows, int width) const {
  if (level < 0 || level > levels_)
    throw WaveletError("layout rows", "level " + std::to_string(level) + " is outside 0.." + std::to_string(levels_));
  const int w = width_ >> level, h = height_ >> level;
  if (rows <= 0 || width <= 0 || y0 < 0 || y0 > h - rows || width > w)
    throw WaveletError("layout rows", std::to_string(width) + " columns of rows [" + std::to_string(y0) + ", " +
                                          std::to_string(y0 + rows) + ") are not inside the " + std::to_string(w) +
                                          "x" + std::to_string(h) + " image of level " + std::to_string(level));
}

// The same chain for both layouts: rows [y0, y1) of level K read rows
// needed() of level K + 1 (its coarse and its detail rows alike), and so on.
template <class T>
std::vector<typename LayoutRowReconstructor<T>::Span> LayoutRowReconstructor<T>::plan(int level, int y0, int y1) const {
  std::vector<Span> rows(levels_ - level + 1);
  rows[0] = {y0, y1};
  for (int k = level + 1; k <= levels_; ++k) {
    const Span& f = rows[k - 1 - level];
    kernel(k).needed(height_ >> k, f.lo, f.hi, &rows[k - level].lo, &rows[k - level].hi);
  }
  return rows;
}

template <class T>
std::vector<Rect> LayoutRowReconstructor<T>::footprint(int level, int y0, int rows, int width) const {
  check(level, y0, rows, width);
  const std::vector<Span> r = plan(level, y0, y0 + rows);
  std::vector<Rect> out;
  if (layout_ == Layout::kStandard) {
    const int w = width_ >> level;  // the widthwise steps need every column of the level
    out.push_back({0, r.back().lo, w, r.back().hi - r.back().lo});
    for (int k = levels_; k > level; --k) {
      const Span& c = r[k - level];
      out.push_back({0, (height_ >> k) + c.lo, w, c.hi - c.lo});
    }
    return out;
  }
  out.push_back({0, r.back().lo, width_ >> levels_, r.back().hi - r.back().lo});
  for (int k = levels_; k > level; --k) {
    const Span& c = r[k - level];
    const int wk = width_ >> k;
    out.push_back({wk, c.lo, wk, c.hi - c.lo});                       // width-detail, height-coarse
    out.push_back({0, (height_ >> k) + c.lo, 2 * wk, c.hi - c.lo});  // height-detail, both halves
  }
  return out;
}

template <class T>
void LayoutRowReconstructor<T>::reconstruct(const CoefficientSource<T>& src, int level, int y0, PlaneView<T> out) {
  check(level, y0, out.height, out.width);
  if (layout_ == Layout::kStandard) standard(src, level, y0, out);
  else nonstandard(src, level, y0, out);
}

// As layouts.cpp's nonstandard reconstruct: per level k, column_step on the
// (W >> (k-1))-wide square, then row_step on its rows; here on the rows the
// band needs. cur_ holds rows [c.lo, c.hi) of the level-k approximation.
template <class T>
void LayoutRowReconstructor<T>::nonstandard(const CoefficientSource<T>& src, int level, int y0, PlaneView<T> out) {
  const std::vector<Span> r = plan(level, y0, y0 + out.height);
  {
    const Span& c = r.back();
    const int wl = width_ >> levels_;
    cur_.resize(static_cast<size_t>(wl) * (c.hi - c.lo));
    src.read({0, c.lo, wl, c.hi - c.lo}, cur_.data(), wl);
  }
  for (int k = levels_; k > level; --k) {
    const LineKernel<T>& kern = kernel(k);
    const Span& c = r[k - level];
    const Span& f = r[k - 1 - level];
    const int wk = width_ >> k, hk = height_ >> k, w = 2 * wk;
    const int crows = c.hi - c.lo, frows = f.hi - f.lo;
    // The top half's rows: the approximation beside the width-detail quadrant.
    top_.resize(static_cast<size_t>(w) * crows);
    for (int y = 0; y < crows; ++y)
      std::memcpy(top_.data() + static_cast<size_t>(y) * w, cur_.data() + static_cast<size_t>(y) * wk, sizeof(T) * wk);
    src.read({wk, c.lo, wk, crows}, top_.data() + wk, w);
    bottom_.resize(static_cast<size_t>(w) * crows);
    src.read({0, hk + c.lo, w, crows}, bottom_.data(), w);
    half_.resize(static_cast<size_t>(w) * frows);
    kern.synthesize_rows(top_.data(), w, bottom_.data(), w, c.lo, crows, hk, f.lo, f.hi, w, half_.data(), w);
    next_.resize(static_cast<size_t>(w) * frows);
    for (int y = 0; y < frows; ++y) {
      T* row = half_.data() + static_cast<size_t>(y) * w;
      kern.synthesize_line(row, row + wk, 0, wk, wk, 0, w, next_.data() + static_cast<size_t>(y) * w);
    }
    cur_.swap(next_);
  }
  const int w = width_ >> level;
  for (int y = 0; y < out.height; ++y)
    std::memcpy(out.row(y), cur_.data() + static_cast<size_t>(y) * w, sizeof(T) * out.width);
}

// As layouts.cpp's standard reconstruct: every level's column_step, then
// every level's row_step; the columns only as far as the result's level
// reaches (the row steps read columns [0, W >> level) alone).
template <class T>
void LayoutRowReconstructor<T>::standard(const CoefficientSource<T>& src, int level, int y0, PlaneView<T> out) {
  const std::vector<Span> r = plan(level, y0, y0 + out.height);
  const int w = width_ >> level;
  {
    const Span& c = r.back();
    cur_.resize(static_cast<size_t>(w) * (c.hi - c.lo));
    src.read({0, c.lo, w, c.hi - c.lo}, cur_.data(), w);
  }
  for (int k = levels_; k > level; --k) {
    const Span& c = r[k - level];
    const Span& f = r[k - 1 - level];
    const int crows = c.hi - c.lo, frows = f.hi - f.lo;
    bottom_.resize(static_cast<size_t>(w) * crows);
    src.read({0, (height_ >> k) + c.lo, w, crows}, bottom_.data(), w);
    next_.resize(static_cast<size_t>(w) * frows);
    kernel(k).synthesize_rows(cur_.data(), w, bottom_.data(), w, c.lo, crows, height_ >> k, f.lo, f.hi, w,
                              next_.data(), w);
    cur_.swap(next_);
  }
  half_.resize(w);
  for (int y = 0; y < out.height; ++y) {
    T* row = cur_.data() + static_cast<size_t>(y) * w;
    for (int k = levels_; k > level; --k) {
      const int lw = width_ >> (k - 1), nw = lw / 2;
      kernel(k).synthesize_line(row, row + nw, 0, nw, nw, 0, lw, half_.data());
      std::memcpy(row, half_.data(), sizeof(T) * lw);
    }
    std::memcpy(out.row(y), row, sizeof(T) * out.width);
  }
}

template class LayoutRowReconstructor<float>;
template class LayoutRowReconstructor<double>;

}  // namespace lw
