// The coefficient codec: exact round trips over many sizes, strides and
// value distributions; nothing written outside the tile; every corrupt,
// truncated or padded blob either throws CodecError or decodes (no crash,
// no out-of-bounds access: run under ASan/UBSan in CI); float tiles bit-exact.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "codec/coefficient_codec.h"
#include "codec/testing/lifting53.h"
#include "tests/codec/fixtures/encoder_hashes.h"
#include "tests/codec/fixtures/fixture_tiles.h"

namespace lw {
namespace {

constexpr int32_t kGuard = 0x5a5a5a5a;
constexpr uint32_t kFloatGuard = 0x7fc0dead;  // a NaN no tile here holds

enum class Dist { kZeros, kLaplacian, kSpikes, kSmooth, kFullRange, kWavelet, kHeightDetail };
const Dist kAllDists[] = {Dist::kZeros,     Dist::kLaplacian, Dist::kSpikes,      Dist::kSmooth,
                          Dist::kFullRange, Dist::kWavelet,   Dist::kHeightDetail};

// A w x h tile (stride w) of the given kind.
std::vector<int32_t> make_tile(Dist d, int w, int h, std::mt19937& rng) {
  const size_t n = static_cast<size_t>(w) * h;
  std::vector<int32_t> v(n, 0);
  switch (d) {
    case Dist::kZeros:
      break;
    case Dist::kLaplacian: {  // detail band: two-sided geometric of a random scale
      const double scale = std::exp(std::uniform_real_distribution<double>(-2, 6)(rng));
      std::geometric_distribution<int> g(1.0 / (1.0 + scale));
      for (int32_t& x : v) x = (rng() & 1) ? -g(rng) : g(rng);
      break;
    }
    case Dist::kSpikes: {  // mostly zero, rare large values, clustered
      std::uniform_int_distribution<int> big(-200000, 200000);
      for (size_t i = 0; i < n; ++i)
        if (rng() % 40 == 0) {
          v[i] = big(rng);
          if (i + 1 < n && rng() % 2) v[i + 1] = big(rng) / 7;
        }
      break;
    }
    case Dist::kSmooth: {  // coarse band: a bright ramp with noise, up to ~65535 * 4
      const double gx = std::uniform_real_distribution<double>(-900, 900)(rng);
      const double gy = std::uniform_real_distribution<double>(-900, 900)(rng);
      std::normal_distribution<double> noise(0, 30);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          v[static_cast<size_t>(y) * w + x] = static_cast<int32_t>(130000 + gx * x + gy * y + noise(rng));
      break;
    }
    case Dist::kFullRange: {  // anything in int32, with the extremes
      std::uniform_int_distribution<int64_t> any(std::numeric_limits<int32_t>::min(), std::numeric_limits<int32_t>::max());
      for (int32_t& x : v) x = static_cast<int32_t>(any(rng));
      v[0] = std::numeric_limits<int32_t>::min();
      v[n - 1] = std::numeric_limits<int32_t>::max();
      if (n > 2) v[n / 2] = std::numeric_limits<int32_t>::min() + 1;
      break;
    }
    case Dist::kWavelet: {  // 5/3 coefficients of a smooth image with edges, one band
      codec::testing::Plane p{2 * w, 2 * h, std::vector<int32_t>(4 * n)};
      std::normal_distribution<double> noise(0, 3);
      for (int y = 0; y < p.h; ++y)
        for (int x = 0; x < p.w; ++x)
          p.at(x, y) = static_cast<int32_t>(128 + 60 * std::sin(x * 0.07) * std::cos(y * 0.05) + ((x / 9 + y / 13) % 2) * 50 +
                                            noise(rng));
      codec::testing::forward53(p, 1);
      const int band_x = (rng() & 1) ? w : 0, band_y = (band_x == 0 || (rng() & 1)) ? h : 0;  // HL, LH or HH
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) v[static_cast<size_t>(y) * w + x] = p.at(band_x + x, band_y + y);
      break;
    }
    case Dist::kHeightDetail: {  // a band split only heightwise: rows smooth, rows unlike each other
      std::normal_distribution<double> noise(0, 1.5), amplitude(0, 60);
      std::uniform_real_distribution<double> phase(0, 6.3);
      const double fx = std::uniform_real_distribution<double>(0.05, 0.3)(rng);
      for (int y = 0; y < h; ++y) {
        const double a = amplitude(rng), b = amplitude(rng) / 4, ph = phase(rng);
        for (int x = 0; x < w; ++x)
          v[static_cast<size_t>(y) * w + x] = static_cast<int32_t>(std::lround(a * std::sin(x * fx + ph) + b * std::cos(x * 0.013) + noise(rng)));
      }
      break;
    }
  }
  return v;
}

// Encodes a copy of `v` laid out with row stride `stride`, after some bytes
// already in the output (the encoder appends).
std::vector<uint8_t> encode_strided(const std::vector<int32_t>& v, int w, int h, int stride) {
  std::vector<int32_t> src(static_cast<size_t>(stride) * h, kGuard);
  for (int y = 0; y < h; ++y) std::copy_n(v.begin() + static_cast<size_t>(y) * w, w, src.begin() + static_cast<size_t>(y) * stride);
  std::vector<uint8_t> out{0xee, 0xee};
  encode_int_tile(src.data(), w, h, stride, &out);
  EXPECT_EQ(out[0], 0xee);
  EXPECT_EQ(out[1], 0xee);
  return std::vector<uint8_t>(out.begin() + 2, out.end());
}

// Decodes into a guarded, strided buffer; checks the guards. Returns the
// tile (stride w), or throws what the decoder threw.
std::vector<int32_t> decode_guarded(const std::vector<uint8_t>& blob, int w, int h, int stride) {
  const int lead = 7;  // guard values before the tile, and after it
  std::vector<int32_t> buf(lead + static_cast<size_t>(stride) * h + lead, kGuard);
  auto check_guards = [&] {
    for (int i = 0; i < lead; ++i) EXPECT_EQ(buf[i], kGuard) << "written before the tile";
    for (size_t i = buf.size() - lead; i < buf.size(); ++i) EXPECT_EQ(buf[i], kGuard) << "written after the tile";
    for (int y = 0; y < h; ++y)
      for (int x = w; x < stride; ++x) EXPECT_EQ(buf[lead + static_cast<size_t>(y) * stride + x], kGuard) << "written in the stride gap";
  };
  try {
    decode_int_tile(blob.data(), blob.size(), w, h, buf.data() + lead, stride);
  } catch (...) {
    check_guards();
    throw;
  }
  check_guards();
  std::vector<int32_t> v(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    std::copy_n(buf.begin() + lead + static_cast<size_t>(y) * stride, w, v.begin() + static_cast<size_t>(y) * w);
  return v;
}

// Decoding must throw CodecError or succeed; anything else fails the test.
void expect_safe_decode(const std::vector<uint8_t>& blob, int w, int h) {
  try {
    decode_guarded(blob, w, h, w + 3);
  } catch (const CodecError&) {
  }
}

TEST(CoefficientCodec, RoundTripsEveryDistributionAtManySizes) {
  std::mt19937 rng(1234);
  std::uniform_int_distribution<int> side_w(1, 300), side_h(1, 200), extra(0, 9);
  int tiles = 0;
  for (int iter = 0; iter < 60; ++iter) {
    for (Dist d : kAllDists) {
      int w = side_w(rng), h = side_h(rng);
      if (iter < 4) w = 1 + iter % 2, h = 1 + iter / 2;  // 1x1, 2x1, 1x2, 2x2
      if (iter == 4) w = 64, h = 64;
      const int stride = w + extra(rng);
      const std::vector<int32_t> v = make_tile(d, w, h, rng);
      const std::vector<uint8_t> blob = encode_strided(v, w, h, stride);
      ASSERT_LE(blob.size(), 1 + 4 * v.size()) << "never larger than stored";
      const std::vector<int32_t> back = decode_guarded(blob, w, h, stride);
      for (size_t i = 0; i < v.size(); ++i) ASSERT_EQ(back[i], v[i]) << "value " << i << " of " << w << "x" << h;
      ++tiles;
    }
  }
  EXPECT_EQ(tiles, 420);
}

TEST(CoefficientCodec, RoundTripsLongThinTilesAndExtremes) {
  std::mt19937 rng(99);
  for (auto [w, h] : {std::pair{4096, 2}, std::pair{2, 4096}, std::pair{4096, 1}, std::pair{1, 4096}, std::pair{3, 3}}) {
    for (Dist d : kAllDists) {
      const std::vector<int32_t> v = make_tile(d, w, h, rng);
      const std::vector<int32_t> back = decode_guarded(encode_strided(v, w, h, w + 1), w, h, w + 1);
      ASSERT_EQ(back, v) << w << "x" << h;
    }
  }
  // Every value at the extremes, alone and mixed.
  for (int32_t a : {std::numeric_limits<int32_t>::min(), std::numeric_limits<int32_t>::max(), -1, 1, 8192, 8193, -8193,
                    65535, -65536, 1 << 30, -(1 << 30)}) {
    std::vector<int32_t> v(64 * 64, a);
    for (size_t i = 0; i < v.size(); i += 5) v[i] = static_cast<int32_t>(i % 7) - 3;
    ASSERT_EQ(decode_guarded(encode_strided(v, 64, 64, 64), 64, 64, 64), v) << a;
  }
}

TEST(CoefficientCodec, SizesAreSensible) {
  std::mt19937 rng(7);
  std::vector<int32_t> zeros(64 * 64, 0);
  EXPECT_EQ(encode_strided(zeros, 64, 64, 64).size(), 1u);
  // Small Laplacian detail values: far below 32 bits, a few bits each.
  std::geometric_distribution<int> g(0.5);
  std::vector<int32_t> small(64 * 64);
  for (int32_t& x : small) x = (rng() & 1) ? -g(rng) : g(rng);
  EXPECT_LT(encode_strided(small, 64, 64, 64).size(), 64 * 64 * 3 / 8);
  // A smooth ramp (a coarse band) costs little through planar prediction.
  std::vector<int32_t> ramp(64 * 64);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) ramp[y * 64 + x] = 100000 + 300 * x + 200 * y;
  EXPECT_LT(encode_strided(ramp, 64, 64, 64).size(), 64 * 64 / 8);
  // Full-range noise falls back to the stored form: 1 + 4 bytes a value.
  const std::vector<int32_t> noise = make_tile(Dist::kFullRange, 64, 64, rng);
  EXPECT_EQ(encode_strided(noise, 64, 64, 64).size(), 1 + 4 * noise.size());
}

TEST(CoefficientCodec, EncodingIsDeterministicAndAppends) {
  std::mt19937 rng(5);
  const std::vector<int32_t> v = make_tile(Dist::kWavelet, 64, 64, rng);
  std::vector<uint8_t> a, b;
  encode_int_tile(v.data(), 64, 64, 64, &a);
  encode_int_tile(v.data(), 64, 64, 64, &b);
  EXPECT_EQ(a, b);
  const size_t one = a.size();
  encode_int_tile(v.data(), 64, 64, 64, &a);
  ASSERT_EQ(a.size(), 2 * one);
  EXPECT_TRUE(std::equal(a.begin(), a.begin() + one, a.begin() + one));
}

TEST(CoefficientCodec, RejectsBadArguments) {
  std::vector<int32_t> v(16, 0);
  std::vector<uint8_t> out;
  EXPECT_THROW(encode_int_tile(v.data(), 0, 4, 4, &out), CodecError);
  EXPECT_THROW(encode_int_tile(v.data(), 4, 0, 4, &out), CodecError);
  EXPECT_THROW(encode_int_tile(v.data(), 4, 4, 3, &out), CodecError);
  EXPECT_THROW(encode_int_tile(v.data(), kMaxTileSide + 1, 1, kMaxTileSide + 1, &out), CodecError);
  EXPECT_THROW(encode_int_tile(nullptr, 4, 4, 4, &out), CodecError);
  encode_int_tile(v.data(), 4, 4, 4, &out);
  EXPECT_THROW(decode_int_tile(out.data(), out.size(), 4, 4, v.data(), 2), CodecError);
  EXPECT_THROW(decode_int_tile(nullptr, 0, 4, 4, v.data(), 4), CodecError);
  EXPECT_THROW(decode_int_tile(out.data(), 0, 4, 4, v.data(), 4), CodecError);
}

// Blobs to damage: every mode, a few sizes.
std::vector<std::tuple<std::vector<uint8_t>, int, int>> sample_blobs(std::mt19937& rng) {
  std::vector<std::tuple<std::vector<uint8_t>, int, int>> blobs;
  for (auto [w, h] : {std::pair{64, 64}, std::pair{17, 5}, std::pair{1, 9}, std::pair{2, 1}})
    for (Dist d : kAllDists) {
      const std::vector<int32_t> v = make_tile(d, w, h, rng);
      blobs.emplace_back(encode_strided(v, w, h, w), w, h);
    }
  return blobs;
}

TEST(CoefficientCodec, TruncatedBlobsThrow) {
  std::mt19937 rng(11);
  for (const auto& [blob, w, h] : sample_blobs(rng)) {
    // Every length for small blobs; a spread of lengths for large ones.
    const size_t step = blob.size() > 600 ? blob.size() / 300 : 1;
    for (size_t len = 0; len < blob.size(); len += step) {
      std::vector<uint8_t> cut(blob.begin(), blob.begin() + len);
      EXPECT_THROW(decode_guarded(cut, w, h, w + 3), CodecError) << "length " << len << " of " << blob.size();
    }
  }
}

TEST(CoefficientCodec, DamagedBlobsThrowOrDecode) {
  std::mt19937 rng(12);
  int thrown = 0, tried = 0;
  for (const auto& [blob, w, h] : sample_blobs(rng)) {
    for (int iter = 0; iter < 60; ++iter) {
      std::vector<uint8_t> bad = blob;
      const int flips = 1 + static_cast<int>(rng() % 3);
      for (int f = 0; f < flips; ++f) bad[rng() % bad.size()] ^= static_cast<uint8_t>(1 + rng() % 255);
      ++tried;
      try {
        decode_guarded(bad, w, h, w + 3);
      } catch (const CodecError&) {
        ++thrown;
      }
    }
    // Junk after a valid blob.
    for (int extra : {1, 2, 7, 100}) {
      std::vector<uint8_t> padded = blob;
      for (int i = 0; i < extra; ++i) padded.push_back(static_cast<uint8_t>(rng()));
      EXPECT_THROW(decode_guarded(padded, w, h, w + 3), CodecError) << extra << " bytes appended";
    }
    // The right blob for a different tile size.
    expect_safe_decode(blob, w + 1, h);
    expect_safe_decode(blob, w, h + 1);
  }
  // The decoder's checks (stream ends, rANS final state, padding) catch most
  // damage; not all, since the integer form has no checksum and a flip in
  // the raw bits (signs, low bits) just changes values.
  EXPECT_GT(thrown, tried / 2);
}

TEST(CoefficientCodec, RandomBytesThrowOrDecode) {
  std::mt19937 rng(13);
  for (int iter = 0; iter < 3000; ++iter) {
    std::vector<uint8_t> junk(rng() % 300);
    for (uint8_t& b : junk) b = static_cast<uint8_t>(rng());
    if (!junk.empty()) junk[0] = static_cast<uint8_t>(rng() % 48);  // mostly known modes
    if (junk.size() > 1 && iter % 2) junk[1] = static_cast<uint8_t>(rng() % 64);  // short first stream
    const int w = 1 + static_cast<int>(rng() % 40), h = 1 + static_cast<int>(rng() % 40);
    expect_safe_decode(junk, w, h);
  }
}

// Row-lifted tiles (modes 5-7, 1-3 levels): rows that are still smooth (a band split only
// heightwise) pick it; it round-trips at every width, odd ones and 2 included.
TEST(CoefficientCodec, RowLiftedModeOnSmoothRows) {
  std::mt19937 rng(31);
  int lifted = 0, tried = 0;
  for (auto [w, h] : {std::pair{64, 64}, std::pair{63, 64}, std::pair{64, 7}, std::pair{5, 9}, std::pair{2, 30},
                      std::pair{3, 3}, std::pair{200, 40}, std::pair{129, 2}}) {
    for (int iter = 0; iter < 3; ++iter) {
      const std::vector<int32_t> v = make_tile(Dist::kHeightDetail, w, h, rng);
      const std::vector<uint8_t> blob = encode_strided(v, w, h, w + 2);
      ASSERT_FALSE(blob.empty());
      ++tried;
      const bool row_lifted = (blob[0] & 7) >= 5;  // modes 5-7, + 8 and/or 32
      if (row_lifted) ++lifted;
      ASSERT_EQ(decode_guarded(blob, w, h, w + 5), v) << w << "x" << h;
    }
  }
  EXPECT_GE(lifted, tried * 2 / 3) << lifted << " of " << tried;
  // Smooth rows with vertical steps as large as int32 allows: the lifting
  // wraps modulo 2^32 but still round-trips (whichever mode wins).
  for (int32_t big : {std::numeric_limits<int32_t>::max(), std::numeric_limits<int32_t>::min(), (1 << 30) + 7}) {
    std::vector<int32_t> v(64 * 64);
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x) v[y * 64 + x] = (x + y) % 3 == 0 ? big : (y % 2 ? big / 3 * -2 : big > 0 ? big - x : big + x);
    ASSERT_EQ(decode_guarded(encode_strided(v, 64, 64, 64), 64, 64, 64), v) << big;
    for (int32_t& x : v) x = (x & 1) ? std::numeric_limits<int32_t>::min() : std::numeric_limits<int32_t>::max();
    const std::vector<uint8_t> blob = encode_strided(v, 64, 64, 64);
    ASSERT_EQ(decode_guarded(blob, 64, 64, 64), v) << big;
  }
  // Alternating extremes: the lifted form is no smaller; another mode wins.
  std::vector<int32_t> alt(64 * 64);
  for (int i = 0; i < 64 * 64; ++i)
    alt[i] = (i + i / 64) % 2 ? std::numeric_limits<int32_t>::min() : std::numeric_limits<int32_t>::max();
  const std::vector<uint8_t> alt_blob = encode_strided(alt, 64, 64, 64);
  ASSERT_EQ(decode_guarded(alt_blob, 64, 64, 64), alt);
  EXPECT_LT(alt_blob[0] & 7, 5) << "mode " << int{alt_blob[0]};
}

// Damaged row-lifted blobs throw CodecError or decode to something; a valid
// stream with values whose inverse lifting leaves int32 just wraps.
TEST(CoefficientCodec, RowLiftedDamageAndForgedBlobs) {
  std::mt19937 rng(32);
  const std::vector<int32_t> v = make_tile(Dist::kHeightDetail, 64, 64, rng);
  const std::vector<uint8_t> blob = encode_strided(v, 64, 64, 64);
  ASSERT_TRUE((blob[0] & 7) >= 5) << int{blob[0]};
  for (size_t len = 0; len < blob.size(); len += 7) {
    std::vector<uint8_t> cut(blob.begin(), blob.begin() + len);
    EXPECT_THROW(decode_guarded(cut, 64, 64, 67), CodecError) << len;
  }
  for (int iter = 0; iter < 300; ++iter) {
    std::vector<uint8_t> bad = blob;
    bad[rng() % bad.size()] ^= static_cast<uint8_t>(1 + rng() % 255);
    expect_safe_decode(bad, 64, 64);
  }
  // A direct (mode 1) blob of extreme values relabelled as modes 5-7.
  for (int w : {1, 2, 3, 64}) {
    std::vector<int32_t> ext(static_cast<size_t>(w) * 9);
    for (size_t i = 0; i < ext.size(); ++i)
      ext[i] = i % 3 == 0 ? std::numeric_limits<int32_t>::max() : i % 3 == 1 ? std::numeric_limits<int32_t>::min() : -1;
    std::vector<uint8_t> forged = encode_strided(ext, w, 9, w);
    if ((forged[0] & 7) != 1 && (forged[0] & 7) < 5) continue;
    for (uint8_t mode : {5, 6, 7}) {
      forged[0] = static_cast<uint8_t>((forged[0] & ~7) | mode);
      expect_safe_decode(forged, w, 9);
    }
  }
}

// --- half-octave tokens (modes 1, 2, 4-7 + 8) ---------------------------------

// A detail-like tile of geometric magnitudes whose signs come in runs along
// rows and columns (what bands of photographs that went through JPEG hold),
// or random signs.
std::vector<int32_t> signed_runs_tile(int w, int h, double scale, bool random_signs, std::mt19937& rng) {
  std::geometric_distribution<int> g(1.0 / (1.0 + scale));
  std::vector<int32_t> v(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int32_t m = g(rng);
      bool negative = rng() & 1;
      if (!random_signs) negative = ((x / 16 + y / 8) % 2 == 0) != (rng() % 16 == 0);
      v[static_cast<size_t>(y) * w + x] = negative ? -m : m;
    }
  return v;
}

// Property: over many random sizes and scales, tiles whose magnitudes are
// mostly small take the half-octave tokens and round-trip exactly with any
// stride, also with rare escapes of every size up to the int32 extremes
// among them; tiles with many large values keep the octaves.
TEST(CoefficientCodec, FineTokensRoundTrip) {
  std::mt19937 rng(41);
  int fine = 0, tiles = 0;
  for (int iter = 0; iter < 300; ++iter) {
    const int w = 1 + static_cast<int>(rng() % 130), h = 1 + static_cast<int>(rng() % 70);
    const double scale = std::exp(std::uniform_real_distribution<double>(-1, 4.5)(rng));
    std::vector<int32_t> v = signed_runs_tile(w, h, scale, iter % 3 == 0, rng);
    if (iter % 4 == 1)  // rare escapes: 129 .. 2^31 - 1 and -2^31 + 1
      for (int k = 0; k < 3; ++k) {
        const int bits = 8 + static_cast<int>(rng() % 24);
        const int32_t m = static_cast<int32_t>(std::min<uint64_t>((uint64_t{1} << bits) + rng() % 977, 0x7fffffffu));
        v[rng() % v.size()] = rng() & 1 ? -m : m;
      }
    if (iter % 7 == 2) v[rng() % v.size()] = std::numeric_limits<int32_t>::min();
    const std::vector<uint8_t> blob = encode_strided(v, w, h, w + static_cast<int>(rng() % 3));
    ++tiles;
    fine += (blob[0] & 8) != 0;
    ASSERT_EQ(decode_guarded(blob, w, h, w + 1 + static_cast<int>(rng() % 4)), v)
        << w << "x" << h << " mode " << int{blob[0]};
  }
  EXPECT_GE(fine, tiles * 3 / 4) << fine << " of " << tiles;
  // Many large values: the octaves, whose escapes are rarer.
  for (int iter = 0; iter < 20; ++iter) {
    const int w = 8 + static_cast<int>(rng() % 60), h = 8 + static_cast<int>(rng() % 60);
    const std::vector<int32_t> v = signed_runs_tile(w, h, 2000.0, true, rng);
    const std::vector<uint8_t> blob = encode_strided(v, w, h, w);
    EXPECT_EQ(blob[0] & 8, 0) << int{blob[0]};
    ASSERT_EQ(decode_guarded(blob, w, h, w), v);
  }
}

// Damaged blobs of the new modes, and valid ones relabelled with the flags
// flipped (another model reading the same bytes), throw CodecError or decode.
TEST(CoefficientCodec, NewModesDamagedAndForgedBlobs) {
  std::mt19937 rng(43);
  int checked = 0;
  for (int iter = 0; iter < 12; ++iter) {
    const int w = 1 + static_cast<int>(rng() % 70), h = 1 + static_cast<int>(rng() % 40);
    const std::vector<int32_t> v = signed_runs_tile(w, h, 3.0 + iter, false, rng);
    const std::vector<uint8_t> blob = encode_strided(v, w, h, w);
    if (!(blob[0] & 8)) continue;
    ++checked;
    for (size_t len = 0; len < blob.size(); len += 1 + blob.size() / 40) {
      std::vector<uint8_t> cut(blob.begin(), blob.begin() + len);
      EXPECT_THROW(decode_guarded(cut, w, h, w + 3), CodecError) << len;
    }
    for (int k = 0; k < 100; ++k) {
      std::vector<uint8_t> bad = blob;
      bad[rng() % bad.size()] ^= static_cast<uint8_t>(1 + rng() % 255);
      expect_safe_decode(bad, w, h);
    }
    for (uint8_t flip : {8, 1, 3, 16, 32}) {
      std::vector<uint8_t> forged = blob;
      forged[0] ^= flip;
      expect_safe_decode(forged, w, h);
    }
  }
  EXPECT_GE(checked, 8);
}

// Property: decoding the first k rows of a tile gives exactly those rows
// of the whole decode, for every mode, many sizes and every k, and writes
// nothing below them; damaged blobs still throw CodecError or decode.
TEST(CoefficientCodec, DecodesTheFirstRowsOnly) {
  std::mt19937 rng(44);
  std::set<int> modes;
  for (int iter = 0; iter < 120; ++iter) {
    const int w = 1 + static_cast<int>(rng() % 90), h = 1 + static_cast<int>(rng() % 70);
    const std::vector<int32_t> v = make_tile(kAllDists[iter % 7], w, h, rng);
    const std::vector<uint8_t> blob = encode_strided(v, w, h, w);
    modes.insert(blob[0]);
    const int stride = w + 2;
    for (int rows : {1, 1 + static_cast<int>(rng() % h), h}) {
      std::vector<int32_t> out(static_cast<size_t>(stride) * h + 3, kGuard);
      decode_int_tile_rows(blob.data(), blob.size(), w, h, rows, out.data(), stride);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < stride; ++x) {
          const int32_t want = y < rows && x < w ? v[static_cast<size_t>(y) * w + x] : kGuard;
          ASSERT_EQ(out[static_cast<size_t>(y) * stride + x], want)
              << w << "x" << h << " rows " << rows << " at " << x << "," << y << " mode " << int{blob[0]};
        }
      std::vector<uint8_t> bad = blob;
      bad[rng() % bad.size()] ^= static_cast<uint8_t>(1 + rng() % 255);
      try {
        decode_int_tile_rows(bad.data(), bad.size(), w, h, rows, out.data(), stride);
      } catch (const CodecError&) {
      }
      for (size_t i = static_cast<size_t>(rows) * stride; i < out.size(); ++i) ASSERT_EQ(out[i], kGuard);
    }
    std::vector<int32_t> out(static_cast<size_t>(w) * h);
    EXPECT_THROW(decode_int_tile_rows(blob.data(), blob.size(), w, h, 0, out.data(), w), CodecError);
    EXPECT_THROW(decode_int_tile_rows(blob.data(), blob.size(), w, h, h + 1, out.data(), w), CodecError);
  }
  EXPECT_GE(modes.size(), 6u);
}

// Decodes every record of a fixture file (make_main_blobs.cpp) and checks
// it against the tile it was made from; returns the modes seen.
std::set<int> check_fixture_blobs(const std::string& name) {
  const std::string path = std::string(LENSWAVE_SOURCE_DIR) + "/tests/codec/fixtures/" + name;
  std::set<int> modes;
  FILE* f = std::fopen(path.c_str(), "rb");
  EXPECT_NE(f, nullptr) << path;
  if (!f) return modes;
  std::vector<uint8_t> bytes;
  for (int c; (c = std::fgetc(f)) != EOF;) bytes.push_back(static_cast<uint8_t>(c));
  std::fclose(f);
  int records = 0;
  for (size_t at = 0; at + 10 <= bytes.size();) {
    const uint8_t* r = bytes.data() + at;
    const int kind = r[0], seed = r[1], w = r[2] | r[3] << 8, h = r[4] | r[5] << 8;
    const size_t n = r[6] | r[7] << 8 | r[8] << 16 | static_cast<size_t>(r[9]) << 24;
    if (at + 10 + n > bytes.size()) break;
    const std::vector<uint8_t> blob(r + 10, r + 10 + n);
    modes.insert(blob[0]);
    EXPECT_EQ(decode_guarded(blob, w, h, w + 2), fixtures::fixture_tile(kind, w, h, static_cast<uint32_t>(seed)))
        << name << ": kind " << kind << " seed " << seed << " " << w << "x" << h << " mode " << int{blob[0]};
    at += 10 + n;
    ++records;
  }
  EXPECT_EQ(records, fixtures::kKinds * 2 * 6) << name;
  return modes;
}

// Blobs coded by main's codec (modes 0-4, 6, 7, before the new modes) decode
// to exactly the tiles they were made from: old stores stay readable. And
// so do blobs of the first codec with the half-octave modes: a change to
// their model (priors, tables, contexts) that round trips alone fails here.
TEST(CoefficientCodec, DecodesOlderCodecsBlobsExactly) {
  EXPECT_EQ(check_fixture_blobs("main_blobs.bin"), (std::set<int>{0, 1, 2, 3, 4, 6, 7}));
  const std::set<int> modes = check_fixture_blobs("fine_blobs.bin");
  EXPECT_TRUE(modes.count(1 | 8) && modes.count(2 | 8)) << modes.size();
}

// The encoder still codes the fixture tiles into exactly the blobs of
// fine_blobs.bin (the codec with half-octave tokens, whose format is this
// one's): encoder speed-ups keep every store's bytes. (A deliberate format
// change regenerates the file with make_main_blobs.cpp.)
TEST(CoefficientCodec, EncodesTheFixtureTilesIntoTheSameBytes) {
  const std::string path = std::string(LENSWAVE_SOURCE_DIR) + "/tests/codec/fixtures/fine_blobs.bin";
  FILE* f = std::fopen(path.c_str(), "rb");
  ASSERT_NE(f, nullptr) << path;
  std::vector<uint8_t> bytes;
  for (int c; (c = std::fgetc(f)) != EOF;) bytes.push_back(static_cast<uint8_t>(c));
  std::fclose(f);
  int records = 0;
  for (size_t at = 0; at + 10 <= bytes.size(); ++records) {
    const uint8_t* r = bytes.data() + at;
    const int kind = r[0], seed = r[1], w = r[2] | r[3] << 8, h = r[4] | r[5] << 8;
    const size_t n = r[6] | r[7] << 8 | r[8] << 16 | static_cast<size_t>(r[9]) << 24;
    ASSERT_LE(at + 10 + n, bytes.size());
    const std::vector<uint8_t> recorded(r + 10, r + 10 + n);
    // Coded from a strided copy, as the store writer's tiles are not.
    const std::vector<int32_t> v = fixtures::fixture_tile(kind, w, h, static_cast<uint32_t>(seed));
    std::vector<int32_t> strided(static_cast<size_t>(w + 3) * h, 12345);
    for (int y = 0; y < h; ++y) std::copy_n(v.begin() + static_cast<size_t>(y) * w, w, strided.begin() + static_cast<size_t>(y) * (w + 3));
    for (const auto& [data, stride] : {std::pair<const int32_t*, int>{v.data(), w}, {strided.data(), w + 3}}) {
      std::vector<uint8_t> blob;
      encode_int_tile(data, w, h, stride, &blob);
      EXPECT_EQ(blob, recorded) << "kind " << kind << " seed " << seed << " " << w << "x" << h << " stride " << stride;
    }
    at += 10 + n;
  }
  EXPECT_EQ(records, fixtures::kKinds * 2 * 6);
}

// And 864 more tiles (every kind, 8 seeds, 12 sizes) code into the bytes
// main's encoder gave them (encoder_hashes.txt, make_encoder_hashes.cpp):
// the size estimates that choose each tile's mode are exact too.
TEST(CoefficientCodec, EncodesManyTilesAsMainsEncoderDid) {
  const std::string path = std::string(LENSWAVE_SOURCE_DIR) + "/tests/codec/fixtures/encoder_hashes.txt";
  FILE* f = std::fopen(path.c_str(), "r");
  ASSERT_NE(f, nullptr) << path;
  int kind, seed, w, h, records = 0, differing = 0;
  size_t size;
  unsigned long long hash;
  while (std::fscanf(f, "%d %d %d %d %zu %llx", &kind, &seed, &w, &h, &size, &hash) == 6) {
    ++records;
    const std::vector<int32_t> v = fixtures::fixture_tile(kind, w, h, static_cast<uint32_t>(100 + seed));
    std::vector<uint8_t> blob;
    encode_int_tile(v.data(), w, h, w, &blob);
    const bool same = blob.size() == size && fixtures::fnv1a(blob) == hash;
    differing += !same;
    EXPECT_TRUE(same) << "kind " << kind << " seed " << seed << " " << w << "x" << h << ": " << blob.size()
                      << " bytes, mode " << int{blob[0]} << " (main's: " << size << " bytes)";
  }
  std::fclose(f);
  EXPECT_EQ(records, fixtures::kKinds * fixtures::kHashSeeds * 12);
  EXPECT_EQ(differing, 0);
}

// --- float tiles --------------------------------------------------------------

std::vector<float> make_float_tile(int w, int h, std::mt19937& rng) {
  std::vector<float> v(static_cast<size_t>(w) * h);
  std::normal_distribution<float> coef(0, 20);
  for (size_t i = 0; i < v.size(); ++i) {
    switch (rng() % 8) {
      case 0: {  // any bit pattern: NaNs with payloads, infinities, denormals
        const uint32_t u = static_cast<uint32_t>(rng());
        std::memcpy(&v[i], &u, 4);
        break;
      }
      case 1:
        v[i] = -0.0f;
        break;
      case 2:
        v[i] = std::numeric_limits<float>::denorm_min() * static_cast<float>(rng() % 100);
        break;
      default:
        v[i] = coef(rng);
    }
  }
  const float specials[] = {std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
                            std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::max(),
                            std::numeric_limits<float>::lowest(), std::numeric_limits<float>::min()};
  for (size_t k = 0; k < 6 && k < v.size(); ++k) v[k] = specials[k];
  return v;
}

uint32_t bits_of(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

TEST(FloatCodec, RoundTripsBitExact) {
  std::mt19937 rng(21);
  for (int iter = 0; iter < 40; ++iter) {
    const int w = 1 + static_cast<int>(rng() % 200), h = 1 + static_cast<int>(rng() % 100);
    const int stride = w + static_cast<int>(rng() % 5);
    const std::vector<float> v = make_float_tile(w, h, rng);
    std::vector<float> src(static_cast<size_t>(stride) * h, 0.0f);
    for (int y = 0; y < h; ++y) std::copy_n(v.begin() + static_cast<size_t>(y) * w, w, src.begin() + static_cast<size_t>(y) * stride);
    std::vector<uint8_t> blob;
    encode_float_tile(src.data(), w, h, stride, &blob);
    std::vector<float> out(static_cast<size_t>(stride) * h + 2);
    for (float& f : out) std::memcpy(&f, &kFloatGuard, 4);
    decode_float_tile(blob.data(), blob.size(), w, h, out.data() + 1, stride);
    EXPECT_EQ(bits_of(out[0]), kFloatGuard);
    EXPECT_EQ(bits_of(out.back()), kFloatGuard);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < stride; ++x) {
        const uint32_t got = bits_of(out[1 + static_cast<size_t>(y) * stride + x]);
        if (x < w)
          ASSERT_EQ(got, bits_of(v[static_cast<size_t>(y) * w + x])) << x << "," << y;
        else
          ASSERT_EQ(got, kFloatGuard) << "written in the stride gap";
      }
  }
}

TEST(FloatCodec, DamagedBlobsThrow) {
  std::mt19937 rng(22);
  const int w = 33, h = 20;
  const std::vector<float> v = make_float_tile(w, h, rng);
  std::vector<uint8_t> blob;
  encode_float_tile(v.data(), w, h, w, &blob);
  std::vector<float> out(static_cast<size_t>(w) * h);
  for (size_t len = 0; len < blob.size(); ++len)
    EXPECT_THROW(decode_float_tile(blob.data(), len, w, h, out.data(), w), CodecError) << len;
  for (int iter = 0; iter < 300; ++iter) {
    std::vector<uint8_t> bad = blob;
    bad[rng() % bad.size()] ^= static_cast<uint8_t>(1 + rng() % 255);
    EXPECT_THROW(decode_float_tile(bad.data(), bad.size(), w, h, out.data(), w), CodecError);  // zstd's checksum
  }
  std::vector<uint8_t> padded = blob;
  padded.push_back(0);
  EXPECT_THROW(decode_float_tile(padded.data(), padded.size(), w, h, out.data(), w), CodecError);
  EXPECT_THROW(decode_float_tile(blob.data(), blob.size(), w + 1, h, out.data(), w + 1), CodecError);
  std::vector<int32_t> iv(static_cast<size_t>(w) * h, 3);
  std::vector<uint8_t> int_blob;
  encode_int_tile(iv.data(), w, h, w, &int_blob);
  EXPECT_THROW(decode_float_tile(int_blob.data(), int_blob.size(), w, h, out.data(), w), CodecError);
  EXPECT_THROW(decode_int_tile(blob.data(), blob.size(), w, h, iv.data(), w), CodecError);
}

}  // namespace
}  // namespace lw
