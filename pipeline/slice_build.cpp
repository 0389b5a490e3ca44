#include "pipeline/slice_build.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <memory>
#include <vector>

#include "io/image_backend.h"
#include "wavelet/layout_streaming_decompose.h"
#include "wavelet/streaming_decompose.h"
#include "wavelet/streaming_lifting.h"

namespace lw {

void pad_integer_row(const float* row, int W, int PW, int C, ColorTransform color, int32_t* padded, int32_t* lo,
                     int32_t* hi) {
  int32_t vlo = *lo, vhi = *hi;
  for (int c = 0; c < C; ++c) {
    int32_t* p = padded + static_cast<size_t>(c) * PW;
    const float* r = row + static_cast<size_t>(c) * W;
    // nearbyint rounds as lrint does (to nearest, ties to even) but is
    // inlined and vectorised (lrint was a call into libm per sample).
    for (int x = 0; x < W; ++x) {
      p[x] = static_cast<int32_t>(std::nearbyint(r[x]));
      vlo = std::min(vlo, p[x]);
      vhi = std::max(vhi, p[x]);
    }
  }
  if (color != ColorTransform::kNone) forward_color(color, padded, padded + PW, padded + 2 * static_cast<size_t>(PW), W);
  for (int c = 0; c < C; ++c) {
    int32_t* p = padded + static_cast<size_t>(c) * PW;
    std::fill(p + W, p + PW, p[W - 1]);  // lossless padding: repeat the last column
  }
  *lo = vlo;
  *hi = vhi;
}

void pad_float_row(const float* row, int W, int PW, int C, float* padded) {
  for (int c = 0; c < C; ++c) {
    float* p = padded + static_cast<size_t>(c) * PW;
    std::copy(row + static_cast<size_t>(c) * W, row + static_cast<size_t>(c + 1) * W, p);
    std::fill(p + W, p + PW, p[W - 1]);  // lossless padding: repeat the last column
  }
}

void build_integer_slice(RowReader& rows, const BalancedScheme& scheme, const SliceShape& s, ColorTransform color,
                         const CoefficientSink<int32_t>& put, const ProgressSink& progress, float* lo, float* hi) {
  const int W = s.width, H = s.height, PW = s.padded_width, PH = s.padded_height, C = s.channels;
  int32_t vlo = INT32_MAX, vhi = INT32_MIN;
  std::vector<std::unique_ptr<IntegerStreamingDecomposer>> dec;
  for (int c = 0; c < C; ++c)
    dec.push_back(std::make_unique<IntegerStreamingDecomposer>(
        scheme, PW, PH, s.levels, [&put, c](int y, int x, int w, const int32_t* v) { put(c, y, x, w, v); }));
  std::vector<float> row(static_cast<size_t>(W) * C);
  std::vector<int32_t> padded(static_cast<size_t>(PW) * C);
  for (int y = 0; y < PH; ++y) {
    if (y < H) {
      rows.next(row.data());
      pad_integer_row(row.data(), W, PW, C, color, padded.data(), &vlo, &vhi);
    }  // below the image: the last row again
    for (int c = 0; c < C; ++c) dec[c]->push_row(padded.data() + static_cast<size_t>(c) * PW);
    if (y % 64 == 63 || y == PH - 1) progress(static_cast<long long>(W) * std::min(64, y % 64 + 1) * H / PH);
  }
  *lo = static_cast<float>(vlo);
  *hi = static_cast<float>(vhi);
}

namespace {

// One streaming float decomposer per channel, of either kind.
class ChannelDecomposers {
 public:
  ChannelDecomposers(const BalancedScheme& scheme, Layout layout, const SliceShape& s,
                     const CoefficientSink<float>& put) {
    for (int c = 0; c < s.channels; ++c) {
      auto sink = [&put, c](int y, int x, int w, const float* v) { put(c, y, x, w, v); };
      if (layout == Layout::kBalanced)
        balanced_.push_back(std::make_unique<StreamingDecomposer>(scheme, s.padded_width, s.padded_height, s.levels, sink));
      else
        other_.push_back(std::make_unique<LayoutStreamingDecomposer>(scheme, layout, s.padded_width, s.padded_height,
                                                                     s.levels, sink));
    }
  }
  void push(int c, const float* row) {
    if (!balanced_.empty()) balanced_[c]->push_row(row);
    else other_[c]->push_row(row);
  }

 private:
  std::vector<std::unique_ptr<StreamingDecomposer>> balanced_;
  std::vector<std::unique_ptr<LayoutStreamingDecomposer>> other_;
};

// Output rows [y0, y1) of the resize of every channel, from the input rows
// they read alone (ImageBackend::resize_source_rows), kept between bands:
// each band's rows overlap the next one's by the filter's reach.
class ResizedBands {
 public:
  ResizedBands(RowReader& rows, const SliceShape& s)
      : rows_(rows), s_(s), row_(static_cast<size_t>(s.width) * s.channels), src_(s.channels) {}

  // `out`: C planes of (y1 - y0) rows of padded_width samples.
  void band(int y0, int y1, float* out) {
    const ImageBackend& resizer = image_backend();
    const int W = s_.width;
    int sy0, sy1;
    resizer.resize_source_rows(W, s_.height, s_.padded_width, s_.padded_height, y0, y1, &sy0, &sy1);
    if (sy0 > first_) {  // rows no later band reads (their sources only move down)
      const int drop = std::min(sy0, read_) - first_;
      for (std::vector<float>& p : src_) p.erase(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(drop) * W);
      first_ += drop;
    }
    for (; read_ < sy1; ++read_) {
      rows_.next(row_.data());
      for (int c = 0; c < s_.channels; ++c)
        src_[c].insert(src_[c].end(), row_.begin() + static_cast<std::ptrdiff_t>(c) * W,
                       row_.begin() + static_cast<std::ptrdiff_t>(c + 1) * W);
    }
    const size_t plane = static_cast<size_t>(y1 - y0) * s_.padded_width;
    for (int c = 0; c < s_.channels; ++c)
      resizer.resize_rows(src_[c].data() + static_cast<size_t>(sy0 - first_) * W, W, s_.height, sy0, sy1,
                          s_.padded_width, s_.padded_height, y0, y1, out + c * plane);
  }

 private:
  RowReader& rows_;
  SliceShape s_;
  std::vector<float> row_;
  std::vector<std::vector<float>> src_;  // per channel: input rows [first_, read_)
  int first_ = 0, read_ = 0;
};

}  // namespace

void build_float_layout_slice(RowReader& rows, const BalancedScheme& scheme, Layout layout, Fit fit,
                              const SliceShape& s, const CoefficientSink<float>& put, const ProgressSink& progress) {
  const int W = s.width, H = s.height, PW = s.padded_width, PH = s.padded_height, C = s.channels;
  ChannelDecomposers dec(scheme, layout, s, put);
  const auto report = [&](int y) {
    if (y % 64 == 63 || y == PH - 1) progress(static_cast<long long>(W) * std::min(64, y % 64 + 1) * H / PH);
  };
  if (fit == Fit::kPad) {
    std::vector<float> row(static_cast<size_t>(W) * C), padded(static_cast<size_t>(PW) * C);
    for (int y = 0; y < PH; ++y) {
      if (y < H) {
        rows.next(row.data());
        pad_float_row(row.data(), W, PW, C, padded.data());
      }  // below the image: the last row again
      for (int c = 0; c < C; ++c) dec.push(c, padded.data() + static_cast<size_t>(c) * PW);
      report(y);
    }
    return;
  }
  constexpr int kBand = 64;  // output rows resized at a time
  ResizedBands resized(rows, s);
  std::vector<float> band(static_cast<size_t>(kBand) * PW * C);
  for (int y0 = 0; y0 < PH; y0 += kBand) {
    const int y1 = std::min(PH, y0 + kBand);
    const size_t plane = static_cast<size_t>(y1 - y0) * PW;
    resized.band(y0, y1, band.data());
    for (int y = y0; y < y1; ++y) {
      for (int c = 0; c < C; ++c) dec.push(c, band.data() + c * plane + static_cast<size_t>(y - y0) * PW);
      report(y);
    }
  }
}

void build_whole_slice(RowReader& rows, const SliceInfo& info, const BuildOptions& o, const std::string& source,
                       const SliceShape& s, const CoefficientSink<float>& put, const ProgressSink& progress) {
  const int W = s.width, H = s.height, PW = s.padded_width, PH = s.padded_height, C = s.channels;
  Image img;
  img.width = W;
  img.height = H;
  img.channel_names = info.channels;
  img.pixel_type = info.pixel_type;
  img.planes.resize(static_cast<size_t>(W) * H * C);
  std::vector<float> row(static_cast<size_t>(W) * C);
  for (int y = 0; y < H; ++y) {
    rows.next(row.data());
    for (int c = 0; c < C; ++c)
      std::copy(row.begin() + static_cast<std::ptrdiff_t>(c) * W, row.begin() + static_cast<std::ptrdiff_t>(c + 1) * W,
                img.plane(c) + static_cast<size_t>(y) * W);
  }
  const TransformData t = build_transform(img, o, source);
  for (int c = 0; c < C; ++c)
    for (int y = 0; y < PH; ++y) put(c, y, 0, PW, t.plane(c) + static_cast<size_t>(y) * PW);
  progress(static_cast<long long>(W) * H);
}

}  // namespace lw
