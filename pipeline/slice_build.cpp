#include "pipeline/slice_build.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <memory>
#include <vector>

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

void build_float_streaming_slice(RowReader& rows, const BalancedScheme& scheme, const SliceShape& s,
                                 const CoefficientSink<float>& put, const ProgressSink& progress) {
  const int W = s.width, H = s.height, PW = s.padded_width, PH = s.padded_height, C = s.channels;
  std::vector<std::unique_ptr<StreamingDecomposer>> dec;
  for (int c = 0; c < C; ++c)
    dec.push_back(std::make_unique<StreamingDecomposer>(
        scheme, PW, PH, s.levels, [&put, c](int y, int x, int w, const float* v) { put(c, y, x, w, v); }));
  std::vector<float> row(static_cast<size_t>(W) * C), padded(static_cast<size_t>(PW) * C);
  for (int y = 0; y < PH; ++y) {
    if (y < H) {
      rows.next(row.data());
      pad_float_row(row.data(), W, PW, C, padded.data());
    }  // below the image: the last row again
    for (int c = 0; c < C; ++c) dec[c]->push_row(padded.data() + static_cast<size_t>(c) * PW);
    if (y % 64 == 63 || y == PH - 1) progress(static_cast<long long>(W) * std::min(64, y % 64 + 1) * H / PH);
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
