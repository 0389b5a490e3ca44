// Contours from data: the iso-contour of a sampled 2D field by marching
// squares, so a segmented slice becomes a contour to tile. Samples sit at
// integer (x, y) = (column, row); the field is taken as below the level
// outside the grid, so every contour closes.
#pragma once
#include <vector>

#include "tiling/contour.h"

namespace lw::tiling {

// Every closed component of {value >= level}'s boundary, in pixel
// coordinates. Saddle cells are decided by the cell's mean. NaN counts as
// below the level.
std::vector<Contour> iso_contours(const float* values, int width, int height, double level);

// The same, fed a row at a time (top to bottom), so a field larger than
// memory need never be whole. kAll holds two rows and every crossing found
// so far; finish() after the height-th row gives iso_contours' result, the
// very same contours in the same order. kLargest stitches the crossings
// into chains as the rows come and keeps, of each loop as it closes, only
// the largest so far (normalized): it holds the chains open across the
// current row and that one loop, not every crossing of the image (a noisy
// field has some in most cells), and finish() gives that loop alone, which
// largest_contour takes as it is; among loops of exactly equal area the
// first to close wins (iso_contours' order differs there).
class IsoContourTracer {
 public:
  enum class Keep { kAll, kLargest };
  IsoContourTracer(int width, int height, double level, Keep keep = Keep::kAll);
  ~IsoContourTracer();
  IsoContourTracer(const IsoContourTracer&) = delete;
  IsoContourTracer& operator=(const IsoContourTracer&) = delete;
  // The next row, `width` samples. Throws std::logic_error past the height.
  void add_row(const float* row);
  // Throws std::logic_error before every row was added.
  std::vector<Contour> finish();

 private:
  struct Crossings;
  void cell_row(int cy);  // cells between rows cy (above_) and cy + 1 (below_)
  void segment(long long from, long long to, const Point2& start);
  int width_, height_, rows_ = 0;
  Keep keep_;
  double level_;
  std::vector<float> above_, below_;
  Crossings* crossings_;
};

// The component enclosing the largest area among `all` (normalized:
// counter-clockwise, consecutive duplicates removed), at height z. Throws
// std::invalid_argument when there is none.
Contour largest_contour(std::vector<Contour> all, double z = 0);

// The component enclosing the largest area (counter-clockwise, consecutive
// duplicates removed), at height z. Throws std::invalid_argument when the
// level crosses nothing.
Contour largest_iso_contour(const float* values, int width, int height, double level, double z = 0);

}  // namespace lw::tiling
