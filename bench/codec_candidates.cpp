// codec_candidates [--quick] IMAGE...: which coder for integer coefficient tiles?
//
// For each image: JPEG 2000's RCT (colour) and a 5-level reversible 5/3
// transform per channel (codec/testing/lifting53.h), the Mallat bands cut
// into 64x64 tiles, then every tile coded on its own by each candidate.
// Prints the total bytes per coder (all channels), encode/decode MPix/s
// (single thread, best of several passes, thread CPU time), and for
// lenswave the bytes by level. Every decode is checked against the input.
// --quick: lenswave only (zstd -19 takes a while).
#include <OpenImageIO/imageio.h>
#include <zstd.h>

#include <algorithm>
#include <ctime>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "codec/coefficient_codec.h"
#include "codec/testing/lifting53.h"

#ifdef LENSWAVE_HAVE_CHARLS
#include <charls/charls.h>
#endif

namespace {

using lw::codec::testing::Plane;
using lw::codec::testing::Tile;

constexpr int kLevels = 5;
constexpr int kTileSide = 64;

struct TileData {
  std::vector<int32_t> v;  // w*h, stride w
  int w, h, band;
};

bool load(const std::string& path, std::vector<Plane>* planes, int* bits) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    std::fprintf(stderr, "%s: %s\n", path.c_str(), OIIO::geterror().c_str());
    return false;
  }
  const OIIO::ImageSpec& spec = in->spec();
  const int w = spec.width, h = spec.height, nc = spec.nchannels;
  std::vector<uint16_t> px(static_cast<size_t>(w) * h * nc);
  if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::UINT16, px.data())) return false;
  *bits = spec.format.size() == 1 ? 8 : 16;
  const int shift = *bits == 8 ? 8 : 0;  // OIIO scales 8-bit to 16-bit: undo
  if (nc >= 3) {
    std::vector<int32_t> rgb(static_cast<size_t>(w) * h * 3);
    for (size_t i = 0; i < static_cast<size_t>(w) * h; ++i)
      for (int c = 0; c < 3; ++c) rgb[3 * i + c] = px[i * nc + c] >> shift;
    *planes = lw::codec::testing::rct(rgb, w, h);
  } else {
    Plane p{w, h, std::vector<int32_t>(static_cast<size_t>(w) * h)};
    for (size_t i = 0; i < p.v.size(); ++i) p.v[i] = px[i * nc] >> shift;
    planes->assign(1, p);
  }
  return true;
}

std::vector<TileData> make_tiles(std::vector<Plane> planes) {
  std::vector<TileData> tiles;
  for (Plane& p : planes) {
    lw::codec::testing::forward53(p, kLevels);
    for (const Tile& t : lw::codec::testing::band_tiles(p.w, p.h, kLevels, kTileSide)) {
      TileData d{std::vector<int32_t>(static_cast<size_t>(t.w) * t.h), t.w, t.h, t.band};
      for (int y = 0; y < t.h; ++y)
        std::copy_n(&p.at(t.x, t.y + y), t.w, d.v.begin() + static_cast<size_t>(y) * t.w);
      tiles.push_back(std::move(d));
    }
  }
  return tiles;
}

// A coder under test: encode appends, decode fills w*h values.
struct Candidate {
  std::string name;
  std::function<void(const TileData&, std::vector<uint8_t>*)> encode;
  std::function<void(const uint8_t*, size_t, const TileData&, int32_t*)> decode;
};

std::vector<uint8_t> shuffled(const TileData& t) {
  const size_t n = t.v.size();
  std::vector<uint8_t> b(4 * n);
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < 4; ++k) b[k * n + i] = static_cast<uint8_t>(static_cast<uint32_t>(t.v[i]) >> (8 * k));
  return b;
}

Candidate zstd_candidate(int level, bool shuffle) {
  Candidate c;
  c.name = std::string("zstd-") + std::to_string(level) + (shuffle ? " shuffled" : " raw");
  c.encode = [level, shuffle](const TileData& t, std::vector<uint8_t>* out) {
    std::vector<uint8_t> src;
    if (shuffle) {
      src = shuffled(t);
    } else {
      src.resize(4 * t.v.size());
      std::memcpy(src.data(), t.v.data(), src.size());
    }
    out->resize(ZSTD_compressBound(src.size()));
    out->resize(ZSTD_compress(out->data(), out->size(), src.data(), src.size(), level));
  };
  c.decode = [shuffle](const uint8_t* d, size_t n, const TileData& t, int32_t* v) {
    thread_local std::vector<uint8_t> buf;
    buf.resize(4 * t.v.size());
    ZSTD_decompress(buf.data(), buf.size(), d, n);
    if (!shuffle) {
      std::memcpy(v, buf.data(), buf.size());
      return;
    }
    const size_t m = t.v.size();
    for (size_t i = 0; i < m; ++i) {
      uint32_t u = 0;
      for (int k = 0; k < 4; ++k) u |= uint32_t{buf[k * m + i]} << (8 * k);
      v[i] = static_cast<int32_t>(u);
    }
  };
  return c;
}

#ifdef LENSWAVE_HAVE_CHARLS
// JPEG-LS of (v - min) per tile, with the 4-byte offset counted; 8 or 16 bits.
Candidate charls_candidate() {
  Candidate c;
  c.name = "CharLS JPEG-LS";
  c.encode = [](const TileData& t, std::vector<uint8_t>* out) {
    const auto [lo, hi] = std::minmax_element(t.v.begin(), t.v.end());
    const int64_t range = int64_t{*hi} - *lo;
    const int bits = std::max(2, range < 256 ? 8 : 16);
    std::vector<uint8_t> src(t.v.size() * (bits / 8));
    for (size_t i = 0; i < t.v.size(); ++i) {
      const uint32_t u = static_cast<uint32_t>(int64_t{t.v[i]} - *lo);
      if (bits == 8)
        src[i] = static_cast<uint8_t>(u);
      else
        std::memcpy(&src[2 * i], &u, 2);  // assumes range < 65536, true for 8-bit images
    }
    int bps = 2;
    while (bps < 16 && (int64_t{1} << bps) <= range) ++bps;
    if (bits == 8) bps = std::min(bps, 8);
    const charls::frame_info fi{static_cast<uint32_t>(t.w), static_cast<uint32_t>(t.h), bps, 1};
    std::vector<uint8_t> coded = charls::jpegls_encoder::encode(src, fi);
    out->resize(4);
    std::memcpy(out->data(), &*lo, 4);
    out->insert(out->end(), coded.begin(), coded.end());
  };
  c.decode = [](const uint8_t* d, size_t n, const TileData& t, int32_t* v) {
    int32_t lo;
    std::memcpy(&lo, d, 4);
    std::vector<uint8_t> src(d + 4, d + n), dst;
    const auto fi = charls::jpegls_decoder::decode(src, dst).first;
    for (size_t i = 0; i < t.v.size(); ++i) {
      uint32_t u = 0;
      if (fi.bits_per_sample <= 8)
        u = dst[i];
      else
        std::memcpy(&u, &dst[2 * i], 2);
      v[i] = static_cast<int32_t>(int64_t{u} + lo);
    }
  };
  return c;
}
#endif

struct Result {
  size_t bytes = 0;
  double encode_mpix = 0, decode_mpix = 0;
  bool exact = true;
  std::vector<size_t> band_bytes;
};

// This thread's CPU time: steadier than wall time on a shared machine.
double thread_seconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// Best of a few timed passes over all tiles (at least ~0.3 s of work).
double best_mpix(size_t samples, const std::function<void()>& pass) {
  double best = 1e30, total = 0;
  for (int i = 0; i < 100 && (i < 5 || total < 0.3); ++i) {
    const double t0 = thread_seconds();
    pass();
    const double dt = thread_seconds() - t0;
    total += dt;
    best = std::min(best, dt);
  }
  return samples / best / 1e6;
}

Result run(const Candidate& c, const std::vector<TileData>& tiles, int bands) {
  Result r;
  r.band_bytes.assign(bands, 0);
  std::vector<std::vector<uint8_t>> blobs(tiles.size());
  size_t samples = 0;
  for (const TileData& t : tiles) samples += t.v.size();
  r.encode_mpix = best_mpix(samples, [&] {
    for (size_t i = 0; i < tiles.size(); ++i) {
      blobs[i].clear();
      c.encode(tiles[i], &blobs[i]);
    }
  });
  for (size_t i = 0; i < tiles.size(); ++i) {
    r.bytes += blobs[i].size();
    r.band_bytes[tiles[i].band] += blobs[i].size();
  }
  std::vector<int32_t> out(kTileSide * kTileSide);
  for (size_t i = 0; i < tiles.size(); ++i) {
    c.decode(blobs[i].data(), blobs[i].size(), tiles[i], out.data());
    if (!std::equal(tiles[i].v.begin(), tiles[i].v.end(), out.begin())) r.exact = false;
  }
  r.decode_mpix = best_mpix(samples, [&] {
    for (size_t i = 0; i < tiles.size(); ++i) c.decode(blobs[i].data(), blobs[i].size(), tiles[i], out.data());
  });
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  int first = 1;
  const bool quick = argc > 1 && std::string(argv[1]) == "--quick";
  if (quick) ++first;
  if (argc <= first) {
    std::fprintf(stderr, "usage: %s [--quick] IMAGE...\n", argv[0]);
    return 2;
  }
  std::vector<Candidate> candidates;
  candidates.push_back({"lenswave",
                        [](const TileData& t, std::vector<uint8_t>* out) {
                          lw::encode_int_tile(t.v.data(), t.w, t.h, t.w, out);
                        },
                        [](const uint8_t* d, size_t n, const TileData& t, int32_t* v) {
                          lw::decode_int_tile(d, n, t.w, t.h, v, t.w);
                        }});
  if (!quick) {
    candidates.push_back(zstd_candidate(3, false));
    candidates.push_back(zstd_candidate(19, false));
    candidates.push_back(zstd_candidate(3, true));
    candidates.push_back(zstd_candidate(19, true));
#ifdef LENSWAVE_HAVE_CHARLS
    candidates.push_back(charls_candidate());
#endif
  }
  int failures = 0;
  for (int a = first; a < argc; ++a) {
    std::vector<Plane> planes;
    int bits = 0;
    if (!load(argv[a], &planes, &bits)) return 1;
    const std::vector<TileData> tiles = make_tiles(planes);
    const int bands = 1 + 3 * kLevels;
    std::printf("%s: %dx%d, %zu channel(s), %d-bit, %zu tiles\n", argv[a], planes[0].w, planes[0].h, planes.size(),
                bits, tiles.size());
    std::printf("  %-20s %10s %8s %10s %10s\n", "coder", "bytes", "bpp", "enc MPix/s", "dec MPix/s");
    const double samples = double(planes[0].w) * planes[0].h;  // bpp per pixel (all channels)
    for (const Candidate& c : candidates) {
      const Result r = run(c, tiles, bands);
      std::printf("  %-20s %10zu %8.3f %10.1f %10.1f%s\n", c.name.c_str(), r.bytes, 8.0 * r.bytes / samples,
                  r.encode_mpix, r.decode_mpix, r.exact ? "" : "  NOT EXACT");
      if (!r.exact) ++failures;
      if (c.name == "lenswave") {
        std::printf("    by level (LL, coarse..fine):");
        std::printf(" %zu", r.band_bytes[0]);
        for (int l = 0; l < kLevels; ++l)
          std::printf(" %zu", r.band_bytes[1 + 3 * l] + r.band_bytes[2 + 3 * l] + r.band_bytes[3 + 3 * l]);
        std::printf("\n");
      }
    }
  }
  return failures == 0 ? 0 : 1;
}
