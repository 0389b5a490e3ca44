// Google Benchmark: single-thread encode and decode throughput of the tile
// codec on realistic coefficients: the 64x64 tiles of a 5-level reversible
// 5/3 transform (JPEG 2000's RCT first) of samples/astronaut.png, 512x512
// RGB, so one pass is a 512x512 RGB window with its whole detail hierarchy
// (786432 coefficients). MPix/s counts coefficients. Float tiles: the same
// coefficients scaled by 1/8 (fractional floats, as a float transform gives).
//
//   codec_bench [--benchmark_filter=Decode]
#include <OpenImageIO/imageio.h>
#include <benchmark/benchmark.h>

#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "codec/coefficient_codec.h"
#include "codec/testing/lifting53.h"

namespace {

struct Tile {
  int w, h;
  std::vector<int32_t> v;
  std::vector<float> f;
  std::vector<uint8_t> coded, coded_float;
};

// The image's RCT planes, or a synthetic 512x512 RGB picture if it is missing.
std::vector<lw::codec::testing::Plane> load_planes() {
  const std::string path = std::string(LENSWAVE_SOURCE_DIR) + "/samples/astronaut.png";
  int w = 512, h = 512;
  std::vector<int32_t> rgb(static_cast<size_t>(w) * h * 3);
  auto in = OIIO::ImageInput::open(path);
  std::vector<uint8_t> px;
  if (in && in->spec().nchannels >= 3) {
    w = in->spec().width, h = in->spec().height;
    const int nc = in->spec().nchannels;
    px.resize(static_cast<size_t>(w) * h * nc);
    if (in->read_image(0, 0, 0, nc, OIIO::TypeDesc::UINT8, px.data())) {
      rgb.resize(static_cast<size_t>(w) * h * 3);
      for (size_t i = 0; i < static_cast<size_t>(w) * h; ++i)
        for (int c = 0; c < 3; ++c) rgb[3 * i + c] = px[i * nc + c];
      return lw::codec::testing::rct(rgb, w, h);
    }
  }
  std::fprintf(stderr, "codec_bench: %s not readable, using a synthetic image\n", path.c_str());
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0, 6);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c)
        rgb[(static_cast<size_t>(y) * w + x) * 3 + c] =
            std::clamp(static_cast<int>(120 + 50 * ((x / 40 + y / 60 + c) % 3) + noise(rng)), 0, 255);
  return lw::codec::testing::rct(rgb, w, h);
}

const std::vector<Tile>& tiles() {
  static const std::vector<Tile> all = [] {
    std::vector<Tile> t;
    for (lw::codec::testing::Plane& p : load_planes()) {
      lw::codec::testing::forward53(p, 5);
      for (const auto& r : lw::codec::testing::band_tiles(p.w, p.h, 5, 64)) {
        Tile tile{r.w, r.h, std::vector<int32_t>(static_cast<size_t>(r.w) * r.h), {}, {}, {}};
        for (int y = 0; y < r.h; ++y)
          for (int x = 0; x < r.w; ++x) tile.v[static_cast<size_t>(y) * r.w + x] = p.at(r.x + x, r.y + y);
        for (int32_t c : tile.v) tile.f.push_back(static_cast<float>(c) * 0.125f);
        lw::encode_int_tile(tile.v.data(), r.w, r.h, r.w, &tile.coded);
        lw::encode_float_tile(tile.f.data(), r.w, r.h, r.w, &tile.coded_float);
        t.push_back(std::move(tile));
      }
    }
    return t;
  }();
  return all;
}

void report(benchmark::State& state, size_t coefficients, size_t bytes) {
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * coefficients));
  state.counters["MPix/s"] =
      benchmark::Counter(static_cast<double>(coefficients) * 1e-6, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["bits/coef"] = 8.0 * static_cast<double>(bytes) / static_cast<double>(coefficients);
}

size_t total_coefficients() {
  size_t n = 0;
  for (const Tile& t : tiles()) n += t.v.size();
  return n;
}

void BM_DecodeIntWindow(benchmark::State& state) {
  std::vector<int32_t> out(64 * 64);
  size_t bytes = 0;
  for (const Tile& t : tiles()) bytes += t.coded.size();
  for (auto _ : state)
    for (const Tile& t : tiles()) {
      lw::decode_int_tile(t.coded.data(), t.coded.size(), t.w, t.h, out.data(), t.w);
      benchmark::DoNotOptimize(out.data());
    }
  report(state, total_coefficients(), bytes);
}
BENCHMARK(BM_DecodeIntWindow)->Unit(benchmark::kMillisecond);

// The same tiles two at a time (decode_int_tile_rows_pair()), as a store's
// reader hands them out: neighbours in the list, paired where their widths
// match (a band's tiles), alone otherwise.
void BM_DecodeIntWindowPairs(benchmark::State& state) {
  std::vector<int32_t> out_a(64 * 64), out_b(64 * 64);
  size_t bytes = 0;
  for (const Tile& t : tiles()) bytes += t.coded.size();
  const std::vector<Tile>& all = tiles();
  for (auto _ : state)
    for (size_t i = 0; i < all.size();) {
      const Tile& a = all[i];
      if (i + 1 < all.size() && all[i + 1].w == a.w) {
        const Tile& b = all[i + 1];
        lw::IntTileToDecode ta{a.coded.data(), a.coded.size(), a.w, a.h, a.h, out_a.data(), a.w, {}};
        lw::IntTileToDecode tb{b.coded.data(), b.coded.size(), b.w, b.h, b.h, out_b.data(), b.w, {}};
        lw::decode_int_tile_rows_pair(&ta, &tb);
        if (!ta.error.empty() || !tb.error.empty()) state.SkipWithError("corrupt tile");
        i += 2;
      } else {
        lw::decode_int_tile(a.coded.data(), a.coded.size(), a.w, a.h, out_a.data(), a.w);
        i += 1;
      }
      benchmark::DoNotOptimize(out_a.data());
      benchmark::DoNotOptimize(out_b.data());
    }
  report(state, total_coefficients(), bytes);
}
BENCHMARK(BM_DecodeIntWindowPairs)->Unit(benchmark::kMillisecond);

void BM_EncodeIntWindow(benchmark::State& state) {
  std::vector<uint8_t> out;
  size_t bytes = 0;
  for (auto _ : state) {
    bytes = 0;
    for (const Tile& t : tiles()) {
      out.clear();
      lw::encode_int_tile(t.v.data(), t.w, t.h, t.w, &out);
      bytes += out.size();
      benchmark::DoNotOptimize(out.data());
    }
  }
  report(state, total_coefficients(), bytes);
}
BENCHMARK(BM_EncodeIntWindow)->Unit(benchmark::kMillisecond);

void BM_DecodeFloatWindow(benchmark::State& state) {
  std::vector<float> out(64 * 64);
  size_t bytes = 0;
  for (const Tile& t : tiles()) bytes += t.coded_float.size();
  for (auto _ : state)
    for (const Tile& t : tiles()) {
      lw::decode_float_tile(t.coded_float.data(), t.coded_float.size(), t.w, t.h, out.data(), t.w);
      benchmark::DoNotOptimize(out.data());
    }
  report(state, total_coefficients(), bytes);
}
BENCHMARK(BM_DecodeFloatWindow)->Unit(benchmark::kMillisecond);

void BM_EncodeFloatWindow(benchmark::State& state) {
  std::vector<uint8_t> out;
  size_t bytes = 0;
  for (auto _ : state) {
    bytes = 0;
    for (const Tile& t : tiles()) {
      out.clear();
      lw::encode_float_tile(t.f.data(), t.w, t.h, t.w, &out);
      bytes += out.size();
      benchmark::DoNotOptimize(out.data());
    }
  }
  report(state, total_coefficients(), bytes);
}
BENCHMARK(BM_EncodeFloatWindow)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
