// Test and benchmark data only (not part of lenswave_codec): realistic
// integer wavelet coefficients before the project's integer transform is
// wired in. JPEG 2000's reversible colour transform and 5/3 lifting with
// symmetric extension, in the Mallat layout, and the 64x64 tiles of each
// band as a store would cut them.
#pragma once
#include <algorithm>
#include <cstdint>
#include <vector>

namespace lw::codec::testing {

struct Plane {
  int w = 0, h = 0;
  std::vector<int32_t> v;  // row-major, stride w
  int32_t& at(int x, int y) { return v[static_cast<size_t>(y) * w + x]; }
};

// Y = floor((R + 2G + B) / 4), U = B - G, V = R - G, from interleaved RGB.
inline std::vector<Plane> rct(const std::vector<int32_t>& rgb, int w, int h) {
  std::vector<Plane> p(3);
  for (Plane& q : p) q = {w, h, std::vector<int32_t>(static_cast<size_t>(w) * h)};
  for (size_t i = 0; i < static_cast<size_t>(w) * h; ++i) {
    const int32_t r = rgb[3 * i], g = rgb[3 * i + 1], b = rgb[3 * i + 2];
    p[0].v[i] = (r + 2 * g + b) >> 2;
    p[1].v[i] = b - g;
    p[2].v[i] = r - g;
  }
  return p;
}

// One 5/3 step on n samples x[0], x[step], ...: lows to the front half
// (ceil(n/2)), highs behind them.
inline void lift53(int32_t* x, int n, std::ptrdiff_t step, std::vector<int32_t>& tmp) {
  if (n < 2) return;
  tmp.resize(n);
  auto at = [&](int i) { return x[i * step]; };
  const int nl = (n + 1) / 2, nh = n / 2;
  int32_t* lo = tmp.data();
  int32_t* hi = tmp.data() + nl;
  for (int i = 0; i < nh; ++i) {
    const int32_t e0 = at(2 * i), e1 = 2 * i + 2 < n ? at(2 * i + 2) : at(2 * i);  // mirror x[n] = x[n-2]
    hi[i] = at(2 * i + 1) - ((e0 + e1) >> 1);
  }
  for (int i = 0; i < nl; ++i) {
    const int32_t d0 = i > 0 ? hi[i - 1] : hi[0];
    const int32_t d1 = i < nh ? hi[i] : hi[nh - 1];
    lo[i] = at(2 * i) + ((d0 + d1 + 2) >> 2);
  }
  for (int i = 0; i < n; ++i) x[i * step] = tmp[i];
}

// `levels` 2D steps in place: each on the low-low corner of the last.
inline void forward53(Plane& p, int levels) {
  std::vector<int32_t> tmp;
  int w = p.w, h = p.h;
  for (int l = 0; l < levels && (w > 1 || h > 1); ++l) {
    for (int y = 0; y < h; ++y) lift53(&p.at(0, y), w, 1, tmp);
    for (int x = 0; x < w; ++x) lift53(&p.at(x, 0), h, p.w, tmp);
    w = (w + 1) / 2;
    h = (h + 1) / 2;
  }
}

struct Tile {
  int x, y, w, h;  // in the plane
  int band;        // 0 = coarsest low-low, then 3 per level, coarse to fine
};

// The bands of a `levels`-step Mallat layout cut into side x side tiles.
inline std::vector<Tile> band_tiles(int w, int h, int levels, int side = 64) {
  std::vector<int> ws{w}, hs{h};
  for (int l = 0; l < levels && (ws.back() > 1 || hs.back() > 1); ++l) {
    ws.push_back((ws.back() + 1) / 2);
    hs.push_back((hs.back() + 1) / 2);
  }
  struct Rect { int x, y, w, h; };
  std::vector<Rect> bands{{0, 0, ws.back(), hs.back()}};
  for (int l = static_cast<int>(ws.size()) - 1; l >= 1; --l) {
    const int lw = ws[l], lh = hs[l], fw = ws[l - 1], fh = hs[l - 1];
    bands.push_back({lw, 0, fw - lw, lh});   // HL
    bands.push_back({0, lh, lw, fh - lh});   // LH
    bands.push_back({lw, lh, fw - lw, fh - lh});  // HH
  }
  std::vector<Tile> tiles;
  for (size_t b = 0; b < bands.size(); ++b) {
    const Rect& r = bands[b];
    for (int ty = 0; ty < r.h; ty += side)
      for (int tx = 0; tx < r.w; tx += side)
        tiles.push_back({r.x + tx, r.y + ty, std::min(side, r.w - tx), std::min(side, r.h - ty), static_cast<int>(b)});
  }
  return tiles;
}

}  // namespace lw::codec::testing
