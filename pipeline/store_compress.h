// `lenswave compress`: a lossy copy of a store with small coefficients
// zeroed (the primer's compression, part 1 section 3.3, on the balanced
// transform). The balanced filters are not orthonormal, so a coefficient's
// magnitude is weighed by the L2 norm of the function it multiplies
// (wavelet/band_norms.h), once per size. The coarse image is always kept.
#pragma once
#include <string>
#include <vector>

namespace lw {

struct CompressOptions {
  double l2_error = -1;  // target relative L2 error (0.05 = 5%), or
  double keep = -1;      // fraction of coefficients to keep
  std::string compression;  // EXR compression of the output; empty: as the input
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
