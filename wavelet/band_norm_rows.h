// BandNorms::weight, a whole layout row at a time: a row's weights depend on
// y only through how many levels' coarse heights (H >> k) it lies below, so
// there are at most levels + 1 distinct rows, all computed up front (reads
// from several threads are safe), as `Weight` (float where a caller multiplies in float, as
// `lenswave compress` always has; double for query windows).
#pragma once
#include <vector>

#include "wavelet/band_norms.h"

namespace lw {

template <class Weight>
class BandNormRows {
 public:
  // The layout of `norms`: width x height, `levels` levels.
  BandNormRows(const BandNorms& norms, int width, int height, int levels)
      : height_(height), levels_(levels), rows_(levels + 1) {
    for (int y = 0; y < height; ++y) {
      std::vector<Weight>& r = rows_[row_class(y)];
      if (!r.empty()) continue;
      r.resize(width);
      for (int x = 0; x < width; ++x) r[x] = static_cast<Weight>(norms.weight(x, y));
    }
  }

  // The weights of layout row y (0 <= y < height), width of them.
  const Weight* row(int y) const { return rows_[row_class(y)].data(); }

 private:
  int row_class(int y) const {
    int cls = 0;
    for (int k = 1; k <= levels_; ++k) cls += y >= (height_ >> k);
    return cls;
  }

  int height_, levels_;
  std::vector<std::vector<Weight>> rows_;  // by row class
};

}  // namespace lw
