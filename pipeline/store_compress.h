// `lenswave compress`: a lossy copy of a store with small coefficients
// zeroed (the primer's compression, part 1 section 3.3, on the balanced
// transform). The balanced filters are not orthonormal, so a coefficient's
// magnitude is weighed by the L2 norm of the function it multiplies
// (wavelet/band_norms.h), once per size. The coarse image is always kept.
//
// --keep streams: the threshold is found in passes over the store, strip of
// tile rows by strip (wavelet/kth_largest.h: the exact value the whole-slice
// selection picks, so the same coefficients go), then the strips are
// thresholded and written, and the error is measured band by band; memory
// stays a few strips whatever the size. --l2-error still holds each slice
// whole (its search reconstructs the slice several times).
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace lw {

struct CompressOptions {
  double l2_error = -1;  // target relative L2 error (0.05 = 5%), or
  double keep = -1;      // fraction of coefficients to keep
  std::string compression;  // EXR compression of the output; empty: as the input
  // --keep's streaming, for tests and tuning (0: defaults): transform rows
  // a strip or band (rounded up to whole tiles for strips), and values the
  // threshold's last pass may collect (smaller: more radix passes).
  int band_rows = 0;
  size_t collect_limit = 0;
  // --keep through the whole-slice path (what --l2-error takes): the
  // reference the streaming one is tested against.
  bool whole_slice = false;
};

struct CompressedSlice {
  int slice = 0;
  long long kept = 0, total = 0;
  double relative_l2_error = 0;  // measured: reconstruction against the lossless one
};

// Reads `in`, writes `out` atomically. Throws IoError (unreadable store,
// non-balanced layout) and std::invalid_argument (options).
std::vector<CompressedSlice> compress_store(const std::string& in, const std::string& out, const CompressOptions& o);

}  // namespace lw
