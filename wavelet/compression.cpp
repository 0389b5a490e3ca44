#include "wavelet/compression.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "wavelet/haar.h"

namespace lw {

double l2_threshold(const std::vector<double>& m, double epsilon) {
  // Infinite magnitudes mark coefficients that are always kept.
  double lo = INFINITY, hi = 0;
  for (double v : m)
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  if (!(lo <= hi)) return 0;
  const double eps2 = epsilon * epsilon;
  const auto discarded = [&](double tau, double* s) {
    long long count = 0;
    *s = 0;
    for (double v : m)
      if (v < tau) {
        *s += v * v;
        ++count;
      }
    return count;
  };
  double s = 0;
  const double above_all = hi * (1 + 1e-12) + 1e-300;
  discarded(above_all, &s);
  if (s < eps2) return above_all;  // everything can go
  long long last_lo = discarded(lo, &s), last_hi = discarded(hi, &s);
  for (int it = 0; it < 200 && last_lo != last_hi; ++it) {
    const double tau = (lo + hi) / 2;
    const long long count = discarded(tau, &s);
    if (s < eps2) {
      lo = tau;
      last_lo = count;
    } else {
      hi = tau;
      last_hi = count;
    }
    if (hi - lo <= 1e-15 * hi) break;
  }
  return lo;
}

double keep_fraction_threshold(const std::vector<double>& m, double fraction) {
  if (!(fraction >= 0 && fraction <= 1)) throw std::invalid_argument("the fraction to keep must be in [0, 1]");
  if (m.empty()) return 0;
  const size_t keep = static_cast<size_t>(std::ceil(fraction * m.size()));
  if (keep == 0) return *std::max_element(m.begin(), m.end()) * (1 + 1e-12) + 1e-300;
  std::vector<double> v = m;
  std::nth_element(v.begin(), v.begin() + (keep - 1), v.end(), std::greater<double>());
  return v[keep - 1];  // magnitudes >= this are kept
}

L1Result greedy_l1_nonstandard_haar(double* c, int n, double epsilon) {
  check_haar_length(n);
  const long long count = static_cast<long long>(n) * n;
  // Footprints: the pixels of a unit coefficient of each stage and
  // quadrant, found by reconstructing one; the others are translates.
  struct Kind {
    int block = 0;               // pixels a side
    std::vector<double> values;  // block x block
  };
  const auto footprint = [&](int x, int y, int block) {
    std::vector<double> img(count, 0.0);
    img[static_cast<long long>(y) * n + x] = 1;
    haar_nonstandard_reconstruct(img.data(), n, HaarNorm::kNormalized);
    Kind k;
    k.block = block;
    for (int v = 0; v < block; ++v)
      for (int u = 0; u < block; ++u) k.values.push_back(img[static_cast<long long>(v) * n + u]);
    return k;
  };
  // Stage h (h = n .. 2) holds quadrants of (h/2)^2 coefficients, each a block of 2n/h pixels.
  std::vector<Kind> kinds;
  std::vector<int> kind_of(count, -1);
  kinds.push_back(footprint(0, 0, n));
  kind_of[0] = 0;
  for (int h = n; h > 1; h /= 2) {
    const int half = h / 2, block = n / half;
    for (int q = 1; q < 4; ++q) {
      const int qx = (q & 1) ? half : 0, qy = (q & 2) ? half : 0;
      kinds.push_back(footprint(qx, qy, block));
      for (int y = 0; y < half; ++y)
        for (int x = 0; x < half; ++x) kind_of[static_cast<long long>(qy + y) * n + qx + x] = static_cast<int>(kinds.size()) - 1;
    }
  }
  std::vector<long long> order(count);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](long long a, long long b) { return std::fabs(c[a]) < std::fabs(c[b]); });
  std::vector<double> delta(count, 0.0);
  L1Result r;
  r.total = count;
  double total = 0;
  for (long long i : order) {
    if (c[i] == 0) continue;
    const Kind& k = kinds[kind_of[i]];
    const int half = n / k.block;  // coefficients a side in this quadrant
    const int x0 = static_cast<int>(i % n) % half * k.block, y0 = static_cast<int>(i / n) % half * k.block;
    double change = 0;
    for (int v = 0; v < k.block; ++v)
      for (int u = 0; u < k.block; ++u) {
        const double d = delta[static_cast<long long>(y0 + v) * n + x0 + u];
        change += std::fabs(d + c[i] * k.values[v * k.block + u]) - std::fabs(d);
      }
    if (total + change >= epsilon) continue;
    for (int v = 0; v < k.block; ++v)
      for (int u = 0; u < k.block; ++u) delta[static_cast<long long>(y0 + v) * n + x0 + u] += c[i] * k.values[v * k.block + u];
    total += change;
    c[i] = 0;
  }
  for (long long i = 0; i < count; ++i) r.kept += c[i] != 0;
  r.error = total;
  return r;
}

template <class T>
void ThresholdedSource<T>::read(const Rect& r, T* dst, std::ptrdiff_t dst_stride) const {
  base_.read(r, dst, dst_stride);
  for (int y = 0; y < r.height; ++y) {
    T* row = dst + y * dst_stride;
    for (int x = 0; x < r.width; ++x)
      if (std::fabs(static_cast<double>(row[x])) * norms_.weight(r.x + x, r.y + y) < threshold_) row[x] = 0;
  }
}

template <class T>
double window_threshold(const CoefficientSource<T>& src, const std::vector<Rect>& footprint, const BandNorms& norms,
                        double fraction) {
  std::vector<double> magnitudes;
  std::vector<T> buf;
  for (const Rect& r : footprint) {
    buf.resize(static_cast<size_t>(r.width) * r.height);
    src.read(r, buf.data(), r.width);
    // The coarse image (infinite weight) is infinite, zero coefficients
    // included: 0 x inf would be NaN, which has no place in the selection.
    for (int y = 0; y < r.height; ++y)
      for (int x = 0; x < r.width; ++x) {
        const double w = norms.weight(r.x + x, r.y + y);
        magnitudes.push_back(std::isinf(w) ? w
                                           : std::fabs(static_cast<double>(buf[static_cast<size_t>(y) * r.width + x])) * w);
      }
  }
  return keep_fraction_threshold(magnitudes, fraction);
}

template class ThresholdedSource<float>;
template class ThresholdedSource<double>;
template double window_threshold(const CoefficientSource<float>&, const std::vector<Rect>&, const BandNorms&, double);
template double window_threshold(const CoefficientSource<double>&, const std::vector<Rect>&, const BandNorms&, double);
template class ThresholdedSource<int32_t>;
template double window_threshold(const CoefficientSource<int32_t>&, const std::vector<Rect>&, const BandNorms&, double);

}  // namespace lw
