#include "pipeline/store_compress.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "common/atomic_file.h"
#include "common/io_error.h"
#include "store/store.h"
#include "wavelet/balanced_scheme.h"
#include "wavelet/band_norms.h"
#include "wavelet/balanced_transform.h"
#include "wavelet/compression.h"

namespace lw {
namespace {

// Weight of every sample of the balanced layout (Figure 1); the integer
// transform's detail samples carry their level's gain.
std::vector<float> weights(int w, int h, int levels, const BalancedScheme& scheme, const PartHeader& ph) {
  const double gains[2] = {ph.detail_gain[0], ph.detail_gain[1]};
  const BandNorms norms = ph.transform == TransformKind::kInteger ? BandNorms(scheme, w, h, levels, gains)
                                                                   : BandNorms(scheme, w, h, levels);
  std::vector<float> out(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) out[static_cast<size_t>(y) * w + x] = static_cast<float>(norms.weight(x, y));
  return out;
}

struct Slice {
  int w = 0, h = 0, channels = 0;
  std::vector<float> coeffs;  // channel after channel, the transform
};

// The image of a slice's coefficients (integer ones exactly, colour
// transform undone, so errors are measured in the input's channels).
std::vector<float> reconstruct(const Slice& s, const BalancedScheme& scheme, int levels, const PartHeader& h) {
  const size_t plane = static_cast<size_t>(s.w) * s.h;
  if (h.transform == TransformKind::kInteger) {
    std::vector<int32_t> v(s.coeffs.begin(), s.coeffs.end());
    BalancedTransform2D<int32_t> engine(scheme);
    for (int c = 0; c < s.channels; ++c) engine.reconstruct(PlaneView<int32_t>{v.data() + c * plane, s.w, s.w, s.h}, levels);
    if (h.color != ColorTransform::kNone) inverse_color(h.color, v.data(), v.data() + plane, v.data() + 2 * plane, plane);
    return std::vector<float>(v.begin(), v.end());
  }
  std::vector<float> img = s.coeffs;
  for (int c = 0; c < s.channels; ++c)
    balanced_reconstruct(PlaneView<float>{img.data() + c * plane, s.w, s.w, s.h}, scheme, levels);
  return img;
}

double distance(const std::vector<float>& a, const std::vector<float>& b) {
  double s = 0;
  for (size_t i = 0; i < a.size(); ++i) s += (static_cast<double>(a[i]) - b[i]) * (static_cast<double>(a[i]) - b[i]);
  return std::sqrt(s);
}

}  // namespace

std::vector<CompressedSlice> compress_store(const std::string& in, const std::string& out, const CompressOptions& o) {
  const bool by_error = o.l2_error >= 0, by_keep = o.keep >= 0;
  if (by_error == by_keep) throw std::invalid_argument("give exactly one of --l2-error and --keep");
  if (by_error && !(o.l2_error > 0 && o.l2_error < 1)) throw std::invalid_argument("--l2-error must be between 0 and 100 percent");
  if (by_keep && !(o.keep > 0 && o.keep <= 1)) throw std::invalid_argument("--keep must be a fraction in (0, 1]");
  const auto store = open_store(in);
  const std::string want = store_extension(store->header(0).codec);
  if (lower_extension(out) != want) throw IoError(out, "a lossy copy of " + in + " is a ." + want + " store like it");
  std::vector<PartHeader> headers;
  for (int p = 0; p < store->parts(); ++p) {
    PartHeader h = store->header(p);
    if (h.layout != Layout::kBalanced)
      throw IoError(in, std::string("compress needs the balanced layout (this store is ") + layout_name(h.layout) + ")");
    if (!o.compression.empty()) h.compression = parse_exr_compression(o.compression);
    char what[96];
    if (by_error) std::snprintf(what, sizeof what, "l2-error %g%%", o.l2_error * 100);
    else std::snprintf(what, sizeof what, "keep %g", o.keep);
    h.lossy = what;
    headers.push_back(h);
  }
  const std::unique_ptr<StoreWriter> writer = create_store(out, headers);
  std::vector<CompressedSlice> stats;
  std::vector<float> wt;
  int wt_w = -1, wt_h = -1, wt_l = -1;
  std::string wt_filter;
  for (int p = 0; p < store->parts(); ++p) {
    const PartHeader& h = headers[p];
    const BalancedScheme& scheme = BalancedScheme::of(h.filter);
    Slice s;
    s.w = h.padded_width;
    s.h = h.padded_height;
    s.channels = static_cast<int>(h.channels.size());
    s.coeffs.resize(static_cast<size_t>(s.w) * s.h * s.channels);
    for (int c = 0; c < s.channels; ++c)
      store->read(p, c, Rect{0, 0, s.w, s.h}, s.coeffs.data() + static_cast<size_t>(c) * s.w * s.h, s.w);
    if (s.w != wt_w || s.h != wt_h || h.levels != wt_l || h.filter != wt_filter) {
      wt = weights(s.w, s.h, h.levels, scheme, h);
      wt_w = s.w, wt_h = s.h, wt_l = h.levels, wt_filter = h.filter;
    }
    const size_t plane = static_cast<size_t>(s.w) * s.h;
    std::vector<double> mag(s.coeffs.size());
    for (size_t i = 0; i < mag.size(); ++i) mag[i] = std::fabs(s.coeffs[i]) * wt[i % plane];
    const std::vector<float> original = reconstruct(s, scheme, h.levels, h);
    double norm = 0;
    for (float v : original) norm += static_cast<double>(v) * v;
    norm = std::sqrt(norm);
    // Zeroes the coefficients of `dst` (a copy of s) under tau; counts the rest.
    const auto apply = [&](double tau, Slice* dst) {
      long long kept = 0;
      for (size_t i = 0; i < mag.size(); ++i) {
        if (mag[i] < tau) dst->coeffs[i] = 0;
        else kept += dst->coeffs[i] != 0 || std::isinf(mag[i]);
      }
      return kept;
    };
    Slice best = s;
    CompressedSlice st;
    st.slice = h.slice;
    st.total = static_cast<long long>(mag.size());
    if (by_keep) {
      st.kept = apply(keep_fraction_threshold(mag, o.keep), &best);
      st.relative_l2_error = norm > 0 ? distance(reconstruct(best, scheme, h.levels, h), original) / norm : 0;
    } else {
      // The weighted sum of squares estimates the error (exact only for an
      // orthonormal basis): search with it, measure the real error, correct
      // the target and search again, keeping the sparsest result within it.
      const double target = o.l2_error * norm;
      double estimate = target;
      bool found = false;
      for (int round = 0; round < 6; ++round) {
        Slice trial = s;
        const long long kept = apply(l2_threshold(mag, estimate), &trial);
        const double err = distance(reconstruct(trial, scheme, h.levels, h), original);
        if (err <= target && (!found || kept < st.kept)) {
          found = true;
          best = std::move(trial);
          st.kept = kept;
          st.relative_l2_error = norm > 0 ? err / norm : 0;
        }
        if (err <= 0 || std::fabs(err - target) <= 0.01 * target) break;
        estimate *= target / err;
      }
      if (!found) st.kept = apply(0, &best);  // nothing can go: keep all
    }
    std::vector<int32_t> row(s.w);
    for (int c = 0; c < s.channels; ++c)
      for (int y = 0; y < s.h; ++y) {
        const float* v = best.coeffs.data() + c * plane + static_cast<size_t>(y) * s.w;
        if (h.transform == TransformKind::kInteger) {
          for (int x = 0; x < s.w; ++x) row[x] = static_cast<int32_t>(v[x]);  // integers, |v| < 2^24
          writer->put(p, c, y, 0, s.w, row.data());
        } else {
          writer->put(p, c, y, 0, s.w, v);
        }
      }
    stats.push_back(st);
  }
  writer->commit();
  return stats;
}

}  // namespace lw
