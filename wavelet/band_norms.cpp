#include "wavelet/band_norms.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "wavelet/balanced_transform.h"

namespace lw {
namespace {

void line_norms(const BalancedScheme& scheme, int n, int levels, std::vector<double>* phi, std::vector<double>* psi) {
  phi->assign(levels + 1, 1.0);
  psi->assign(levels + 1, 0.0);
  std::vector<double> line(n);
  const auto norm_of = [&](int k, int at) {
    std::fill(line.begin(), line.end(), 0.0);
    line[at] = 1;
    balanced_reconstruct_1d(line.data(), n, scheme, k);
    double s = 0;
    for (double v : line) s += v * v;
    return std::sqrt(s);
  };
  for (int k = 1; k <= levels; ++k) {
    (*phi)[k] = norm_of(k, (n >> k) / 2);
    (*psi)[k] = norm_of(k, (n >> k) + (n >> k) / 2);
  }
}

}  // namespace

BandNorms::BandNorms(const BalancedScheme& scheme, int width, int height, int levels)
    : width_(width), height_(height), levels_(levels) {
  line_norms(scheme, width, levels, &phi_x_, &psi_x_);
  line_norms(scheme, height, levels, &phi_y_, &psi_y_);
}

BandNorms::BandNorms(const BalancedScheme& scheme, int width, int height, int levels, const double (&detail_gain)[2])
    : BandNorms(scheme, width, height, levels) {
  for (int k = 1; k <= levels; ++k) {
    const double g = std::fabs(detail_gain[k % 2 == 1 ? 0 : 1]);
    psi_x_[k] *= g;
    psi_y_[k] *= g;
  }
}

double BandNorms::weight(int x, int y) const {
  // The finest level k whose bands hold (x, y): k.1 is rows [H>>k, H>>(k-1))
  // x columns [0, W>>(k-1)); k.2 is columns [W>>k, W>>(k-1)) x rows [0, H>>k).
  for (int k = 1; k <= levels_; ++k) {
    const int wk = width_ >> k, hk = height_ >> k;
    if (y >= hk && y < (height_ >> (k - 1)) && x < (width_ >> (k - 1))) return psi_y_[k] * phi_x_[k - 1];
    if (x >= wk && x < (width_ >> (k - 1)) && y < hk) return psi_x_[k] * phi_y_[k];
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace lw
