#include "pipeline/store_compress.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <new>
#include <numeric>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "common/atomic_file.h"
#include "common/io_error.h"
#include "pipeline/reconstruct_bands.h"
#include "pipeline/source_errors.h"
#include "store/store.h"
#include "wavelet/balanced_scheme.h"
#include "wavelet/band_norm_rows.h"
#include "wavelet/band_norms.h"
#include "wavelet/balanced_transform.h"
#include "wavelet/compression.h"
#include "wavelet/dropped_energy_threshold.h"
#include "wavelet/kth_largest.h"
#include "wavelet/roi.h"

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

// --keep, streaming. A coefficient's weighted magnitude, as the whole-slice
// selection has always computed it: |c| x its band's norm, a float product.
// The coarse image (infinite weight) is infinite, zero coefficients
// included (0 x inf would be NaN, which has no place in the order).
inline float weighted(float c, float w) { return std::isinf(w) ? w : std::fabs(c) * w; }

BandNorms norms_of(const BalancedScheme& scheme, const PartHeader& h) {
  const double gains[2] = {h.detail_gain[0], h.detail_gain[1]};
  return h.transform == TransformKind::kInteger ? BandNorms(scheme, h.padded_width, h.padded_height, h.levels, gains)
                                                : BandNorms(scheme, h.padded_width, h.padded_height, h.levels);
}

// Every strip of `rows` transform rows (full width) of every channel, as
// float (integer parts exactly: |c| < 2^24): f(y0, height, channel, samples),
// samples row-major, padded_width a row. Each strip's tiles are decoded at
// once on all cores.
template <class F>
void for_each_strip(const StoreReader& store, int part, int rows, std::vector<float>& buf, const F& f) {
  const PartHeader& h = store.header(part);
  const int W = h.padded_width, H = h.padded_height, C = static_cast<int>(h.channels.size());
  std::vector<int> channels(C);
  std::iota(channels.begin(), channels.end(), 0);
  buf.resize(static_cast<size_t>(W) * rows);
  for (int y0 = 0; y0 < H; y0 += rows) {
    const Rect r{0, y0, W, std::min(rows, H - y0)};
    store.prefetch(part, channels, {r});
    for (int c = 0; c < C; ++c) {
      store.read(part, c, r, buf.data(), W);
      f(y0, r.height, c, buf.data());
    }
  }
}

// `base` with the coefficients compress drops (weighted magnitude < tau) zero.
template <class T>
class KeptSource : public CoefficientSource<T> {
 public:
  KeptSource(const CoefficientSource<T>& base, const BandNormRows<float>& weights, double tau)
      : base_(base), weights_(weights), tau_(tau) {}
  void read(const Rect& r, T* dst, std::ptrdiff_t stride) const override {
    base_.read(r, dst, stride);
    for (int y = 0; y < r.height; ++y) {
      T* row = dst + y * stride;
      const float* w = weights_.row(r.y + y) + r.x;
      for (int x = 0; x < r.width; ++x)
        if (weighted(static_cast<float>(row[x]), w[x]) < tau_) row[x] = 0;
    }
  }

 private:
  const CoefficientSource<T>& base_;
  const BandNormRows<float>& weights_;
  double tau_;
};

// The squared norms of a slice's lossless reconstruction and of the kept
// coefficients' error against it, over the padded slice and every channel
// (T = int32_t for integer parts: exact, colour transform undone; float
// otherwise), reconstructed band of rows by band. Each row's sum is taken
// left to right and the rows' sums channel by channel, top to bottom,
// whatever the band height: the whole-slice and the streamed --l2-error
// searches see the same numbers and so make the same choices.
struct ErrorSums {
  double norm2 = 0, diff2 = 0;
};

template <class T>
ErrorSums error_sums(const PartHeader& h, const std::vector<const CoefficientSource<T>*>& all,
                     const BandNormRows<float>& weights, float tau, int band_rows,
                     const std::function<void(const std::vector<Rect>&)>& prefetch) {
  const int W = h.padded_width, H = h.padded_height, C = static_cast<int>(h.channels.size());
  RoiReconstructor<T> roi(BalancedScheme::of(h.filter), W, H, h.levels);
  std::vector<KeptSource<T>> kept;
  kept.reserve(C);
  for (int c = 0; c < C; ++c) kept.emplace_back(*all[c], weights, tau);
  std::vector<T> a, b;  // lossless, lossy: every channel of a band
  std::vector<double> norm_rows(static_cast<size_t>(C) * H), diff_rows(static_cast<size_t>(C) * H);
  const bool lossless = !(tau > 0);  // nothing goes: the lossy image is the lossless one
  for (int y0 = 0; y0 < H; y0 += band_rows) {
    const RoiRequest req{0, 0, y0, W, std::min(band_rows, H - y0), 0};
    const size_t n = static_cast<size_t>(W) * req.height;
    a.resize(n * C);
    b.resize(lossless ? 0 : n * C);
    if (prefetch) prefetch(roi.footprint(req, false));
    for (int c = 0; c < C; ++c) {
      roi.reconstruct(*all[c], req, PlaneView<T>{a.data() + c * n, W, W, req.height});
      if (!lossless) roi.reconstruct(kept[c], req, PlaneView<T>{b.data() + c * n, W, W, req.height});
    }
    if constexpr (std::is_same_v<T, int32_t>) {
      if (h.color != ColorTransform::kNone) {
        inverse_color(h.color, a.data(), a.data() + n, a.data() + 2 * n, n);
        if (!lossless) inverse_color(h.color, b.data(), b.data() + n, b.data() + 2 * n, n);
      }
    }
    const std::vector<T>& lossy = lossless ? a : b;
    for (int c = 0; c < C; ++c)
      for (int y = 0; y < req.height; ++y) {
        const size_t at = c * n + static_cast<size_t>(y) * W;
        double norm = 0, diff = 0;
        for (int x = 0; x < W; ++x) {
          const double o = static_cast<float>(a[at + x]), k = static_cast<float>(lossy[at + x]);
          norm += o * o;
          diff += (k - o) * (k - o);
        }
        norm_rows[static_cast<size_t>(c) * H + y0 + y] = norm;
        diff_rows[static_cast<size_t>(c) * H + y0 + y] = diff;
      }
  }
  ErrorSums e;
  for (size_t i = 0; i < norm_rows.size(); ++i) {
    e.norm2 += norm_rows[i];
    e.diff2 += diff_rows[i];
  }
  return e;
}

// error_sums over a part of the store, its tiles fetched band by band.
template <class T, class Source>
ErrorSums store_error_sums(const StoreReader& store, int part, const BandNormRows<float>& weights, float tau,
                           int band_rows) {
  const PartHeader& h = store.header(part);
  const int C = static_cast<int>(h.channels.size());
  std::vector<Source> sources;
  sources.reserve(C);
  for (int c = 0; c < C; ++c) sources.emplace_back(store, part, c);
  std::vector<const CoefficientSource<T>*> all;
  for (const Source& s : sources) all.push_back(&s);
  std::vector<int> channels(C);
  std::iota(channels.begin(), channels.end(), 0);
  return error_sums<T>(h, all, weights, tau, band_rows,
                       [&](const std::vector<Rect>& rects) { store.prefetch(part, channels, rects); });
}

double relative(const ErrorSums& e) { return e.norm2 > 0 ? std::sqrt(e.diff2) / std::sqrt(e.norm2) : 0; }

// --l2-error's search, the same for both paths (see store_compress.h):
// `pass(sel)` feeds every weighted magnitude of the part to sel once,
// `measure(tau)` gives the error sums of keeping magnitudes >= tau. The
// weighted sum of squares estimates the error (exact only for an
// orthonormal basis): search with it, measure the real error, correct the
// target and search again, keeping the sparsest result within it.
struct L2Choice {
  float tau = 0;  // magnitudes < tau go
  long long kept = 0;
  double relative_l2_error = 0;
};

// The zero coefficients of a part, by weight, and all of them.
struct ZeroCounts {
  long long total = 0, coarse = 0, detail = 0;
  void add(float c, float w) {
    ++total;
    if (c == 0) ++(std::isinf(w) ? coarse : detail);
  }
};

template <class Pass, class Measure>
L2Choice search_l2(double l2_error, const ZeroCounts& zeros, const Pass& pass, const Measure& measure) {
  DroppedEnergyThreshold sel;
  sel.begin_pass();
  pass(sel);
  sel.end_pass();
  const ErrorSums lossless = measure(0.0f);
  const double norm = std::sqrt(lossless.norm2), target = l2_error * norm;
  L2Choice best;
  bool found = false;
  double estimate = target;
  for (int round = 0; round < 6; ++round) {
    while (!sel.resolved(estimate)) {
      sel.begin_pass();
      pass(sel);
      sel.end_pass();
    }
    const float tau = sel.threshold(estimate);
    // Zero coefficients count as kept only where their magnitude is: the
    // coarse image's (infinite), and every one once tau is 0.
    const long long kept = sel.kept(estimate) - zeros.coarse - (tau <= 0 ? zeros.detail : 0);
    const ErrorSums e = measure(tau);
    const double err = std::sqrt(e.diff2);
    if (err <= target && (!found || kept < best.kept)) {
      found = true;
      best = {tau, kept, relative(e)};
    }
    if (err <= 0 || std::fabs(err - target) <= 0.01 * target) break;
    estimate *= target / err;
  }
  if (!found) best = {0.0f, zeros.total - zeros.coarse - zeros.detail, 0};  // nothing can go: keep all
  return best;
}

// One part by --keep, streaming (see store_compress.h): the selection's
// passes, then the thresholded strips into `writer`, then the error.
CompressedSlice keep_part(const StoreReader& store, int p, const PartHeader& h, const CompressOptions& o,
                          StoreWriter& writer) {
  const BalancedScheme& scheme = BalancedScheme::of(h.filter);
  const BandNorms norms = norms_of(scheme, h);
  const BandNormRows<float> weights(norms, h.padded_width, h.padded_height, h.levels);
  const int W = h.padded_width;
  const int tile = std::max(1, h.tile_size);
  const int band_rows = o.band_rows > 0 ? o.band_rows : default_band_rows(h, 0);
  const int strip_rows = (band_rows + tile - 1) / tile * tile;
  CompressedSlice st;
  st.slice = h.slice;
  st.total = static_cast<long long>(W) * h.padded_height * static_cast<long long>(h.channels.size());
  // keep_fraction_threshold's rank: the ceil(fraction x count)-th largest.
  const long long k = static_cast<long long>(std::ceil(o.keep * static_cast<double>(static_cast<size_t>(st.total))));
  std::vector<float> buf;
  KthLargest select(st.total, std::clamp(k, 1LL, st.total), o.collect_limit > 0 ? o.collect_limit : size_t{1} << 22);
  while (!select.done()) {
    select.begin_pass();
    for_each_strip(store, p, strip_rows, buf, [&](int y0, int rows, int, const float* v) {
      for (int y = 0; y < rows; ++y) {
        const float* w = weights.row(y0 + y);
        const float* row = v + static_cast<size_t>(y) * W;
        for (int x = 0; x < W; ++x) select.add(weighted(row[x], w[x]));
      }
    });
    select.end_pass();
  }
  const double tau = select.value();  // magnitudes >= tau are kept
  std::vector<int32_t> ints(h.transform == TransformKind::kInteger ? W : 0);
  std::vector<float> kept_row(W);
  for_each_strip(store, p, strip_rows, buf, [&](int y0, int rows, int c, const float* v) {
    for (int y = 0; y < rows; ++y) {
      const float* w = weights.row(y0 + y);
      const float* row = v + static_cast<size_t>(y) * W;
      for (int x = 0; x < W; ++x) {
        kept_row[x] = weighted(row[x], w[x]) < tau ? 0.0f : row[x];
        st.kept += kept_row[x] != 0;
      }
      if (h.transform == TransformKind::kInteger) {
        for (int x = 0; x < W; ++x) ints[x] = static_cast<int32_t>(kept_row[x]);  // integers, |v| < 2^24
        writer.put(p, c, y0 + y, 0, W, ints.data());
      } else {
        writer.put(p, c, y0 + y, 0, W, kept_row.data());
      }
    }
  });
  st.relative_l2_error = with_source(store.name(), [&] {
    return relative(h.transform == TransformKind::kInteger
                        ? store_error_sums<int32_t, IntegerStoreSource>(store, p, weights, static_cast<float>(tau), band_rows)
                        : store_error_sums<float, StoreSource>(store, p, weights, static_cast<float>(tau), band_rows));
  });
  return st;
}

// The part's coefficients thresholded at tau, strip by strip, into `writer`.
void write_kept(const StoreReader& store, int p, const PartHeader& h, const BandNormRows<float>& weights, float tau,
                int strip_rows, StoreWriter& writer) {
  const int W = h.padded_width;
  std::vector<float> buf, kept_row(W);
  std::vector<int32_t> ints(h.transform == TransformKind::kInteger ? W : 0);
  for_each_strip(store, p, strip_rows, buf, [&](int y0, int rows, int c, const float* v) {
    for (int y = 0; y < rows; ++y) {
      const float* w = weights.row(y0 + y);
      const float* row = v + static_cast<size_t>(y) * W;
      for (int x = 0; x < W; ++x) kept_row[x] = weighted(row[x], w[x]) < tau ? 0.0f : row[x];
      if (h.transform == TransformKind::kInteger) {
        for (int x = 0; x < W; ++x) ints[x] = static_cast<int32_t>(kept_row[x]);  // integers, |v| < 2^24
        writer.put(p, c, y0 + y, 0, W, ints.data());
      } else {
        writer.put(p, c, y0 + y, 0, W, kept_row.data());
      }
    }
  });
}

// One part by --l2-error, streaming: the search's passes over strips, its
// measures band by band, then the thresholded strips into `writer`.
CompressedSlice l2_part(const StoreReader& store, int p, const PartHeader& h, const CompressOptions& o,
                        StoreWriter& writer) {
  const BandNorms norms = norms_of(BalancedScheme::of(h.filter), h);
  const BandNormRows<float> weights(norms, h.padded_width, h.padded_height, h.levels);
  const int W = h.padded_width;
  const int tile = std::max(1, h.tile_size);
  const int band_rows = o.band_rows > 0 ? o.band_rows : default_band_rows(h, 0);
  const int strip_rows = (band_rows + tile - 1) / tile * tile;
  std::vector<float> buf;
  ZeroCounts zeros;
  bool counted = false;
  const auto pass = [&](DroppedEnergyThreshold& sel) {
    for_each_strip(store, p, strip_rows, buf, [&](int y0, int rows, int, const float* v) {
      for (int y = 0; y < rows; ++y) {
        const float* w = weights.row(y0 + y);
        const float* row = v + static_cast<size_t>(y) * W;
        for (int x = 0; x < W; ++x) {
          sel.add(weighted(row[x], w[x]));
          if (!counted) zeros.add(row[x], w[x]);
        }
      }
    });
    counted = true;
  };
  const auto measure = [&](float tau) {
    return with_source(store.name(), [&] {
      return h.transform == TransformKind::kInteger
                 ? store_error_sums<int32_t, IntegerStoreSource>(store, p, weights, tau, band_rows)
                 : store_error_sums<float, StoreSource>(store, p, weights, tau, band_rows);
    });
  };
  const L2Choice choice = search_l2(o.l2_error, zeros, pass, measure);  // zeros: counted by its first pass
  write_kept(store, p, h, weights, choice.tau, strip_rows, writer);
  CompressedSlice st;
  st.slice = h.slice;
  st.total = zeros.total;
  st.kept = choice.kept;
  st.relative_l2_error = choice.relative_l2_error;
  return st;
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
    h.depthwise_levels = 0;  // the copy holds each slice's own coefficients (format 3)
    h.depthwise_filter.clear();
    h.depthwise_context = 0;
    headers.push_back(h);
  }
  const std::unique_ptr<StoreWriter> writer = create_store(out, headers);
  std::vector<CompressedSlice> stats;
  std::vector<float> wt;
  int wt_w = -1, wt_h = -1, wt_l = -1;
  std::string wt_filter;
  if (!o.whole_slice) {
    // About two bands' tiles (strips and bands share what they overlap),
    // not the default 256 MiB.
    size_t cache = 0;
    for (const PartHeader& h : headers)
      cache = std::max(cache, band_cache_bytes(h, 0, o.band_rows > 0 ? o.band_rows : default_band_rows(h, 0)));
    store->cache().set_byte_budget(cache);
    for (int p = 0; p < store->parts(); ++p)
      stats.push_back(by_keep ? keep_part(*store, p, headers[p], o, *writer) : l2_part(*store, p, headers[p], o, *writer));
    writer->commit();
    return stats;
  }
  // The whole-slice path (the reference the streamed ones are tested
  // against): about 32 bytes a coefficient.
  try {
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
      for (size_t i = 0; i < mag.size(); ++i) mag[i] = weighted(s.coeffs[i], wt[i % plane]);
      // Zeroes the coefficients of `dst` (a copy of s) under tau; counts the rest.
      const auto apply = [&](double tau, Slice* dst) {
        long long kept = 0;
        for (size_t i = 0; i < mag.size(); ++i) {
          if (mag[i] < tau) dst->coeffs[i] = 0;
          else kept += dst->coeffs[i] != 0;
        }
        return kept;
      };
      Slice best = s;
      CompressedSlice st;
      st.slice = h.slice;
      st.total = static_cast<long long>(mag.size());
      if (by_keep) {
        const std::vector<float> original = reconstruct(s, scheme, h.levels, h);
        double norm = 0;
        for (float v : original) norm += static_cast<double>(v) * v;
        norm = std::sqrt(norm);
        st.kept = apply(keep_fraction_threshold(mag, o.keep), &best);
        st.relative_l2_error = norm > 0 ? distance(reconstruct(best, scheme, h.levels, h), original) / norm : 0;
      } else {
        // The streamed search (l2_part) over the slice in memory: its
        // magnitudes in order, its measures on the whole slice at once.
        const BandNormRows<float> rows(norms_of(scheme, h), s.w, s.h, h.levels);
        ZeroCounts zeros;
        const auto pass = [&](DroppedEnergyThreshold& sel) {
          for (size_t i = 0; i < mag.size(); ++i) sel.add(static_cast<float>(mag[i]));
        };
        for (size_t i = 0; i < mag.size(); ++i) zeros.add(s.coeffs[i], wt[i % plane]);
        const auto measure = [&](float tau) {
          if (h.transform == TransformKind::kInteger) {
            std::vector<int32_t> ints(s.coeffs.begin(), s.coeffs.end());
            std::vector<PlaneSource<int32_t>> planes;
            std::vector<const CoefficientSource<int32_t>*> all;
            for (int c = 0; c < s.channels; ++c) planes.emplace_back(PlaneView<const int32_t>{ints.data() + c * plane, s.w, s.w, s.h});
            for (const auto& q : planes) all.push_back(&q);
            return error_sums<int32_t>(h, all, rows, tau, s.h, nullptr);
          }
          std::vector<PlaneSource<float>> planes;
          std::vector<const CoefficientSource<float>*> all;
          for (int c = 0; c < s.channels; ++c) planes.emplace_back(PlaneView<const float>{s.coeffs.data() + c * plane, s.w, s.w, s.h});
          for (const auto& q : planes) all.push_back(&q);
          return error_sums<float>(h, all, rows, tau, s.h, nullptr);
        };
        const L2Choice choice = search_l2(o.l2_error, zeros, pass, measure);
        st.kept = choice.kept;
        st.relative_l2_error = choice.relative_l2_error;
        for (size_t i = 0; i < mag.size(); ++i)
          if (static_cast<float>(mag[i]) < choice.tau) best.coeffs[i] = 0;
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
  } catch (const std::bad_alloc&) {
    const PartHeader& h = headers[stats.size()];
    const double need = 32.0 * h.padded_width * h.padded_height * h.channels.size();
    throw IoError(in, "out of memory: the whole-slice path holds each slice whole (" + std::to_string(h.padded_width) +
                          "x" + std::to_string(h.padded_height) + " needs about " +
                          std::to_string(static_cast<long long>(need / (1 << 20)) + 1) + " MiB)");
  }
  writer->commit();
  return stats;
}

}  // namespace lw
