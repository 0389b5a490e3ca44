#include "wavelet/layouts.h"

#include <cstring>
#include <vector>

#include "wavelet/error.h"
#include "wavelet/parallel.h"
#include "wavelet/sizing.h"

namespace lw {

const char* layout_name(Layout l) {
  switch (l) {
    case Layout::kBalanced: return "balanced";
    case Layout::kStandard: return "standard";
    case Layout::kNonstandard: return "nonstandard";
  }
  return "?";
}

Layout parse_layout(const std::string& s) {
  for (Layout l : {Layout::kBalanced, Layout::kStandard, Layout::kNonstandard})
    if (s == layout_name(l)) return l;
  throw WaveletError("layout", "unknown layout '" + s + "' (known: balanced, standard, nonstandard)");
}

namespace {

// One heightwise step on rows [0, h) of all `w` columns, through scratch.
template <class T>
void column_step(PlaneView<T> p, int w, int h, const LineKernel<T>& kern, bool forward, std::vector<T>& s,
                 int threads) {
  s.resize(static_cast<size_t>(w) * h);
  const int nh = h / 2;
  // Bands of whole output rows per thread, as in BalancedTransform2D.
  if (forward) {
    parallel_for(nh, threads, [&](int b, int e) {
      kern.analyze_rows(p.data, p.stride, nh, w, s.data(), w, s.data() + static_cast<size_t>(nh) * w, w, b, e);
    });
  } else {
    parallel_for(h, threads, [&](int b, int e) {
      kern.synthesize_rows(p.data, p.stride, p.row(nh), p.stride, 0, nh, nh, b, e, w, s.data() + static_cast<size_t>(b) * w, w);
    });
  }
  for (int y = 0; y < h; ++y) std::memcpy(p.row(y), s.data() + static_cast<size_t>(y) * w, sizeof(T) * w);
}

// One widthwise step on the first `w` samples of rows [0, h).
template <class T>
void row_step(PlaneView<T> p, int w, int h, const LineKernel<T>& kern, bool forward, int threads) {
  const int nw = w / 2;
  parallel_for(h, threads, [&](int b, int e) {
    std::vector<T> tmp(w);
    for (int y = b; y < e; ++y) {
      T* r = p.row(y);
      if (forward) kern.analyze_line(r, nw, tmp.data(), tmp.data() + nw);
      else kern.synthesize_line(r, r + nw, 0, nw, nw, 0, w, tmp.data());
      std::memcpy(r, tmp.data(), sizeof(T) * w);
    }
  });
}

}  // namespace

template <class T>
void decompose(PlaneView<T> p, const BalancedScheme& scheme, int levels, Layout layout, TransformOptions o) {
  if (layout == Layout::kBalanced) return balanced_decompose(p, scheme, levels, o);
  check_levels(p.width, p.height, levels, scheme, "decompose");
  const LineKernel<T> kern[2] = {{scheme.filters(), scheme.level(1)}, {scheme.filters(), scheme.level(2)}};
  std::vector<T> s;
  if (layout == Layout::kStandard) {
    for (int k = 1; k <= levels; ++k) row_step(p, p.width >> (k - 1), p.height, kern[(k - 1) % 2], true, o.threads);
    for (int k = 1; k <= levels; ++k) column_step(p, p.width, p.height >> (k - 1), kern[(k - 1) % 2], true, s, o.threads);
    return;
  }
  for (int k = 1; k <= levels; ++k) {
    const int w = p.width >> (k - 1), h = p.height >> (k - 1);
    row_step(p, w, h, kern[(k - 1) % 2], true, o.threads);
    column_step(p, w, h, kern[(k - 1) % 2], true, s, o.threads);
  }
}

template <class T>
void reconstruct(PlaneView<T> p, const BalancedScheme& scheme, int levels, int to_level, Layout layout,
                 TransformOptions o) {
  if (layout == Layout::kBalanced) return balanced_reconstruct(p, scheme, levels, to_level, o);
  check_levels(p.width, p.height, levels, scheme, "reconstruct");
  if (to_level < 0 || to_level > levels) throw WaveletError("reconstruct", "level outside 0..levels");
  const LineKernel<T> kern[2] = {{scheme.filters(), scheme.level(1)}, {scheme.filters(), scheme.level(2)}};
  std::vector<T> s;
  if (layout == Layout::kStandard) {
    // Row and column transforms commute: undo the columns, then the rows of
    // the column-coarse part.
    for (int k = levels; k > to_level; --k)
      column_step(p, p.width, p.height >> (k - 1), kern[(k - 1) % 2], false, s, o.threads);
    for (int k = levels; k > to_level; --k)
      row_step(p, p.width >> (k - 1), p.height >> to_level, kern[(k - 1) % 2], false, o.threads);
    return;
  }
  for (int k = levels; k > to_level; --k) {
    const int w = p.width >> (k - 1), h = p.height >> (k - 1);
    column_step(p, w, h, kern[(k - 1) % 2], false, s, o.threads);
    row_step(p, w, h, kern[(k - 1) % 2], false, o.threads);
  }
}

template void decompose<float>(PlaneView<float>, const BalancedScheme&, int, Layout, TransformOptions);
template void decompose<double>(PlaneView<double>, const BalancedScheme&, int, Layout, TransformOptions);
template void reconstruct<float>(PlaneView<float>, const BalancedScheme&, int, int, Layout, TransformOptions);
template void reconstruct<double>(PlaneView<double>, const BalancedScheme&, int, int, Layout, TransformOptions);

}  // namespace lw
