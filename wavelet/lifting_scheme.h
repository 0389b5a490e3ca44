// The reversible integer form of a balanced scheme: its polyphase matrix
// factored into lifting steps (Daubechies and Sweldens, "Factoring wavelet
// transforms into lifting steps", 1998), derived from the filter tables and
// the level's alignment (balanced_scheme.h), not written out per set.
//
// A line of 2n fine samples is split into two channels of n samples,
//   y0[i] = f[2i + phase]       (becomes the coarse line c),
//   y1[i] = f[2i + 1 - phase]   (becomes the detail line d),
// and each step adds to one channel a rounded filter of the other:
//   y_target[i] += floor(sum_t w_t * y_other[i + t] + 1/2).
// Whatever the rounding, a step is undone by subtracting the same value, so
// integers come back bit for bit at any depth. Reads outside [0, n) mirror
// (whole- or half-sample, per channel and end, as the symmetric extension of
// f implies); that boundary rule is the integer transform's own, so samples
// near the ends differ from the float transform's, the interior does not
// (up to rounding).
//
// Scaling: the factorization is steered so that the coarse channel has gain
// exactly 1 (extra lifting steps where the Euclidean algorithm ends on a
// constant other than 1), keeping coarse images in the input's units. The
// detail channel keeps the determinant as an unnormalised gain: in the
// interior, the float transform's d_{i - detail_shift} equals
// detail_gain * (integer d_i), up to rounding.
#pragma once
#include <string>
#include <vector>

#include "wavelet/balanced_scheme.h"

namespace lw {

struct LiftingTap {
  int offset = 0;    // reads y_other[i + offset]
  double weight = 0;
};

struct LiftingStep {
  int target = 1;  // 0: the coarse channel y0 is updated from y1; 1: y1 from y0
  std::vector<LiftingTap> taps;
};

struct LiftingScheme {
  int phase = 0;  // y0[i] = f[2i + phase]
  std::vector<LiftingStep> steps;
  double detail_gain = 1;
  int detail_shift = 0;
  // Mirror at each end of each channel: ends[channel][0 = left, 1 = right]
  // is kWholeSymmetric or kHalfSymmetric.
  Extension ends[2][2] = {{Extension::kHalfSymmetric, Extension::kHalfSymmetric},
                          {Extension::kHalfSymmetric, Extension::kHalfSymmetric}};
  int total_taps() const;
};

// Derives the factorization for one level's scheme of `filters`. Throws
// WaveletError when the polyphase matrix has no lifting form (its
// determinant is not a monomial: not a perfect-reconstruction FIR bank).
LiftingScheme derive_lifting(const FilterSet& filters, const LineScheme& scheme);

// Channel index that position j (any integer) of a channel of n samples
// reads after mirroring at the ends.
int mirror_index(int j, int n, Extension left, Extension right);

// "phase 0: y1 += -0.5(y0[i] + y0[i+1]); y0 += 0.25(...); detail gain -0.5"
std::string describe(const LiftingScheme& s);

}  // namespace lw
