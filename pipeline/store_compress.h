// `lenswave compress`: a lossy copy of a store with small coefficients
// zeroed (the primer's compression, part 1 section 3.3, on the balanced
// transform). The balanced filters are not orthonormal, so a coefficient's
// magnitude is weighed by the L2 norm of the function it multiplies
// (wavelet/band_norms.h), once per size. The coarse image is always kept.
//
// Both stream, in memory that stays a few strips whatever the size. --keep:
// the threshold is found in passes over the store, strip of tile rows by
// strip (wavelet/kth_largest.h: the exact value the whole-slice selection
// picks, so the same coefficients go), then the strips are thresholded and
// written, and the error is measured band by band. --l2-error: the same
// passes fill a histogram of the weighted magnitudes with exact sums of
// squares (wavelet/dropped_energy_threshold.h), from which each round of
// its search takes the threshold that drops an estimated energy; the round
// reconstructs the slice band by band to measure the real error (sums in a
// fixed order of rows), and corrects the estimate; at most 6 rounds, each a
// pass or two over the store. The whole-slice path makes the same choices
// from the slice in memory: the same file, byte for byte.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace lw {

struct CompressOptions {
  double l2_error = -1;  // target relative L2 error (0.05 = 5%), or
  double keep = -1;      // fraction of coefficients to keep
  std::string compression;  // EXR compression of the output; empty: as the input
  // The streaming, for tests and tuning (0: defaults): transform rows a
  // strip or band (rounded up to whole tiles for strips), and values
  // --keep's last pass may collect (smaller: more radix passes).
  int band_rows = 0;
  size_t collect_limit = 0;
  // The whole-slice path, each slice in memory: the reference the streaming
  // one is tested against.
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
