// L2 norms of the balanced transform's synthesis functions, per band of the
// Figure-1 layout, so coefficient magnitudes compare across levels (the
// balanced filters are not orthonormal). A 2D function is the tensor
// product of 1D ones: heightwise detail k.1 is psi_k(y) phi_(k-1)(x),
// widthwise detail k.2 is psi_k(x) phi_k(y). The 1D norms come from
// reconstructing an impulse in the middle of each band.
#pragma once
#include <vector>

#include "wavelet/balanced_scheme.h"

namespace lw {

class BandNorms {
 public:
  BandNorms(const BalancedScheme& scheme, int width, int height, int levels);
  // For the integer transform, whose detail samples are the float ones
  // divided by the detail gain of their level (odd, even): each detail
  // band's weight grows by that gain.
  BandNorms(const BalancedScheme& scheme, int width, int height, int levels, const double (&detail_gain)[2]);
  // The norm for the sample at (x, y) of the layout; infinity in the level-L
  // coarse image (never to be dropped).
  double weight(int x, int y) const;

 private:
  int width_, height_, levels_;
  std::vector<double> phi_x_, psi_x_, phi_y_, psi_y_;  // [k], k = 0..levels (phi[0] = 1)
};

}  // namespace lw
