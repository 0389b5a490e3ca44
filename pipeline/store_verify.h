// A store's slice against the input it was built from, band of rows by
// band of rows (pipeline/reconstruct_bands.h beside the input's rows), so
// that memory stays bounded whatever the size: the comparison behind
// `lenswave verify`.
#pragma once
#include <string>

#include "io/slice_source.h"
#include "store/store.h"

namespace lw {

struct SliceCheck {
  // Over the finite input samples compared: the largest |got - want|, the
  // largest |want|, and ||got - want|| / ||want|| (0 when want is all 0).
  double worst = 0, scale = 0, rel_l2 = 0;
  // The pixel of the first difference (integer data, stop_at_first_difference)
  // or of the largest one, with both values; x = -1 when none differs.
  int x = -1, y = -1, channel = -1;
  double got = 0, want = 0;
  bool stopped = false;  // stopped at (x, y): the other statistics cover only the rows before
};

// Reconstructs level 0 of `part` (cropped to the original size) and compares
// it with `rows`, the input slice's rows from the top. Integer data is
// compared after rounding and clamping to the type; with
// stop_at_first_difference, integer data stops at the first pixel that
// differs. Throws IoError (from the store or the input).
SliceCheck check_slice(const StoreReader& store, int part, RowReader& rows, PixelType type,
                       bool stop_at_first_difference);

}  // namespace lw
