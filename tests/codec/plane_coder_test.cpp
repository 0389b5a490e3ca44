// The plane decoder against main's one-pass decoder (kept as
// tests/codec/reference_plane_decoder.cpp): over many random planes, sizes,
// token sets and row counts, valid and damaged streams, the fast decoder
// (alone and two planes at once) gives exactly the reference's verdict,
// values and stream positions. And decode_int_tile_rows_pair() gives what
// two decode_int_tile_rows() calls give, corrupt tiles' reasons included.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "codec/bit_io.h"
#include "codec/coefficient_codec.h"
#include "codec/plane_coder.h"
#include "codec/rans.h"
#include "tests/codec/reference_plane_decoder.h"

namespace lw::codec {
namespace {

// A w x h plane (stride w) whose magnitudes are geometric of mean 2^scale
// (scale -2 .. 14: mostly zeros up to escapes), with rare values of any
// size up to the int32 extremes where `extremes`.
std::vector<int32_t> make_plane(int w, int h, std::mt19937& rng, bool extremes) {
  const double scale = std::uniform_real_distribution<double>(-2, 14)(rng);
  std::geometric_distribution<int> g(1.0 / (1.0 + std::exp2(scale)));
  std::vector<int32_t> v(static_cast<size_t>(w) * h);
  for (int32_t& x : v) {
    int32_t m = std::min(g(rng), 1 << 30);
    if (extremes && rng() % 50 == 0) {
      const int bits = static_cast<int>(rng() % 32);
      m = static_cast<int32_t>(rng() >> (31 - std::min(bits, 31)) >> 1);
    }
    x = (rng() & 1) ? -m : m;
    if (extremes && rng() % 500 == 0) x = std::numeric_limits<int32_t>::min();
    if (extremes && rng() % 500 == 0) x = std::numeric_limits<int32_t>::max();
  }
  return v;
}

// The three streams encode_plane() makes of a plane.
struct Streams {
  TokenSet set;
  int w, h;
  std::vector<uint8_t> left, right, bits;
};

Streams encode(const std::vector<int32_t>& v, int w, int h, TokenSet set) {
  Streams s{set, w, h, {}, {}, {}};
  RansEncoder left, right;
  BitWriter bits(&s.bits);
  encode_plane(v.data(), w, h, w, set, &left, &right, &bits);
  bits.flush();
  if (w > 1)
    RansEncoder::finish_pair(&left, &s.left, &right, &s.right);
  else
    left.finish(&s.left);
  return s;
}

// Flips, overwrites or cuts a few bytes of one of the streams.
void damage(Streams* s, std::mt19937& rng) {
  std::vector<uint8_t>* const streams[] = {&s->left, &s->right, &s->bits};
  // A plane of width 1 has no right stream.
  std::vector<uint8_t>& b = *streams[s->w > 1 ? rng() % 3 : 2 * (rng() % 2)];
  if (b.empty()) {
    b.push_back(static_cast<uint8_t>(rng()));
    return;
  }
  switch (rng() % 3) {
    case 0:
      b[rng() % b.size()] ^= static_cast<uint8_t>(1u << (rng() % 8));
      break;
    case 1:
      for (int i = 0; i < 3; ++i) b[rng() % b.size()] = static_cast<uint8_t>(rng());
      break;
    default:
      b.resize(rng() % b.size());
  }
}

// The streams copied into one buffer, each followed by the zeros its decoder
// may read ahead (as coefficient_codec.cpp lays them out), and decoders on them.
struct Padded {
  std::vector<uint8_t> buf;
  RansDecoder left, right;
  BitReader bits;
  explicit Padded(const Streams& s) {
    const size_t rans_pad = kRansReadAhead(s.w), bits_pad = kBitReadAhead(kMaxRowRawBits(s.w));
    buf.assign(s.left.size() + s.right.size() + s.bits.size() + 2 * rans_pad + bits_pad, 0);
    uint8_t* const l = buf.data();
    uint8_t* const r = l + s.left.size() + rans_pad;
    uint8_t* const b = r + s.right.size() + rans_pad;
    std::copy(s.left.begin(), s.left.end(), l);
    std::copy(s.right.begin(), s.right.end(), r);
    std::copy(s.bits.begin(), s.bits.end(), b);
    left = RansDecoder(l, l + s.left.size());
    right = RansDecoder(r, r + s.right.size());
    bits = BitReader(b, b + s.bits.size());
  }
};

// What a decode left: its verdict, the rows it wrote, where its streams ended.
struct Outcome {
  bool valid;
  std::vector<int32_t> values;  // rows x w; only compared where valid
  bool left_finished, right_finished, bits_finished, overrun;
  size_t bits_consumed;
};

bool operator==(const Outcome& a, const Outcome& b) {
  if (a.valid != b.valid) return false;
  if (!a.valid) return true;  // the caller throws; what the rows hold is unspecified
  return a.values == b.values && a.left_finished == b.left_finished && a.right_finished == b.right_finished &&
         a.bits_finished == b.bits_finished && a.overrun == b.overrun && a.bits_consumed == b.bits_consumed;
}

Outcome outcome_of(bool valid, std::vector<int32_t> values, const Padded& p) {
  return {valid,
          std::move(values),
          p.left.finished(),
          p.right.finished(),
          p.bits.finished(),
          p.left.overrun() || p.right.overrun() || p.bits.overrun(),
          p.bits.consumed()};
}

using PlaneDecoder = bool (*)(TokenSet, RansDecoder*, RansDecoder*, BitReader*, int, int, int, int32_t*,
                              std::ptrdiff_t);

Outcome decode_with(PlaneDecoder decode, const Streams& s, int rows) {
  Padded p(s);
  std::vector<int32_t> out(static_cast<size_t>(s.w) * rows, 0);
  const bool valid = decode(s.set, &p.left, &p.right, &p.bits, s.w, s.h, rows, out.data(), s.w);
  return outcome_of(valid, std::move(out), p);
}

// Two planes of one width at once; their outcomes.
std::pair<Outcome, Outcome> decode_pair(const Streams& a, int rows_a, const Streams& b, int rows_b) {
  Padded pa(a), pb(b);
  std::vector<int32_t> out_a(static_cast<size_t>(a.w) * rows_a, 0), out_b(static_cast<size_t>(b.w) * rows_b, 0);
  bool valid[2];
  decode_plane_pair({a.set, &pa.left, &pa.right, &pa.bits, a.w, a.h, rows_a, out_a.data(), a.w},
                    {b.set, &pb.left, &pb.right, &pb.bits, b.w, b.h, rows_b, out_b.data(), b.w}, valid);
  return {outcome_of(valid[0], std::move(out_a), pa), outcome_of(valid[1], std::move(out_b), pb)};
}

int random_side(std::mt19937& rng) {
  static const int kSides[] = {1, 2, 3, 4, 5, 7, 8, 15, 16, 17, 31, 32, 33, 63, 64, 65, 100, 128, 257};
  return kSides[rng() % (sizeof kSides / sizeof kSides[0])];
}

TokenSet random_set(const std::vector<int32_t>& v, int w, int h, std::mt19937& rng) {
  // Mostly the encoder's own choice; sometimes the other set, so that both
  // code large and small magnitudes and every escape.
  const TokenSet chosen = choose_token_set(v.data(), w, h, w);
  if (rng() % 3) return chosen;
  return chosen == TokenSet::kOctaves ? TokenSet::kHalfOctaves : TokenSet::kOctaves;
}

// Property: every valid stream decodes, whole and cut to any first rows,
// into the plane it was made from, exactly as the reference decodes it.
TEST(PlaneDecoder, DecodesWhatMainsDecoderDecodes) {
  std::mt19937 rng(21);
  for (int iter = 0; iter < 1500; ++iter) {
    const int w = random_side(rng), h = random_side(rng);
    const std::vector<int32_t> v = make_plane(w, h, rng, iter % 3 == 0);
    const Streams s = encode(v, w, h, random_set(v, w, h, rng));
    const int rows = iter % 2 ? h : 1 + static_cast<int>(rng() % h);
    const Outcome fast = decode_with(decode_plane, s, rows);
    const Outcome reference = decode_with(decode_plane_reference, s, rows);
    ASSERT_TRUE(reference.valid) << w << "x" << h;
    ASSERT_TRUE(fast == reference) << "plane " << iter << ", " << w << "x" << h << ", " << rows << " rows";
    ASSERT_TRUE(std::equal(fast.values.begin(), fast.values.end(), v.begin())) << iter;
    if (rows == h) {
      ASSERT_TRUE(fast.left_finished && fast.bits_finished && (w == 1 || fast.right_finished));
    }
  }
}

// Property: a damaged stream gets the reference's verdict, and where both
// call it valid, the same values and stream positions.
TEST(PlaneDecoder, DamagedStreamsGetMainsVerdict) {
  std::mt19937 rng(2121);
  int invalid = 0;
  for (int iter = 0; iter < 3000; ++iter) {
    const int w = random_side(rng), h = random_side(rng);
    const std::vector<int32_t> v = make_plane(w, h, rng, iter % 2 == 0);
    Streams s = encode(v, w, h, random_set(v, w, h, rng));
    damage(&s, rng);
    const int rows = iter % 2 ? h : 1 + static_cast<int>(rng() % h);
    const Outcome fast = decode_with(decode_plane, s, rows);
    const Outcome reference = decode_with(decode_plane_reference, s, rows);
    ASSERT_TRUE(fast == reference) << "plane " << iter << ", " << w << "x" << h << ", valid " << fast.valid << " vs "
                                   << reference.valid;
    invalid += !reference.valid;
  }
  EXPECT_GT(invalid, 100);  // the damage does reach the verdicts
}

// Property: two planes of a width decoded at once (any heights, token sets,
// row counts, damaged or not) give what each gives alone.
TEST(PlaneDecoder, PairsDecodeAsTwoPlanesAlone) {
  std::mt19937 rng(4242);
  for (int iter = 0; iter < 1500; ++iter) {
    const int w = random_side(rng), ha = random_side(rng), hb = iter % 4 ? ha : random_side(rng);
    const std::vector<int32_t> va = make_plane(w, ha, rng, iter % 3 == 0);
    const std::vector<int32_t> vb = make_plane(w, hb, rng, iter % 5 == 0);
    Streams a = encode(va, w, ha, random_set(va, w, ha, rng));
    Streams b = encode(vb, w, hb, random_set(vb, w, hb, rng));
    if (iter % 4 == 1) damage(&a, rng);
    if (iter % 4 == 2) damage(&b, rng);
    const int rows_a = iter % 3 ? ha : 1 + static_cast<int>(rng() % ha);
    const int rows_b = iter % 2 ? hb : 1 + static_cast<int>(rng() % hb);
    const auto [fast_a, fast_b] = decode_pair(a, rows_a, b, rows_b);
    ASSERT_TRUE(fast_a == decode_with(decode_plane_reference, a, rows_a)) << "pair " << iter << ", a";
    ASSERT_TRUE(fast_b == decode_with(decode_plane_reference, b, rows_b)) << "pair " << iter << ", b";
  }
}

// --- two tiles at once ------------------------------------------------------------

struct Decoded {
  std::vector<int32_t> values;
  std::string error;
};

Decoded decode_alone(const std::vector<uint8_t>& blob, int w, int h, int rows) {
  Decoded d{std::vector<int32_t>(static_cast<size_t>(w) * rows, 0), {}};
  try {
    decode_int_tile_rows(blob.data(), blob.size(), w, h, rows, d.values.data(), w);
  } catch (const CodecError& e) {
    d.error = e.what();
  }
  return d;
}

// Property: decode_int_tile_rows_pair() gives each tile what
// decode_int_tile_rows() gives it: the values, or the same reason it is
// corrupt; every mode, widths equal or not, damaged blobs too.
TEST(PlaneDecoder, TilePairsDecodeAsTwoTilesAlone) {
  std::mt19937 rng(77);
  int paired_errors = 0;
  for (int iter = 0; iter < 2000; ++iter) {
    const int wa = random_side(rng), wb = iter % 5 ? wa : random_side(rng);
    const int ha = random_side(rng), hb = random_side(rng);
    std::vector<uint8_t> blobs[2];
    const int ws[2] = {wa, wb}, hs[2] = {ha, hb};
    for (int t = 0; t < 2; ++t) {
      std::vector<int32_t> v = make_plane(ws[t], hs[t], rng, iter % 3 == 0);
      if (iter % 11 == 0) std::fill(v.begin(), v.end(), 0);  // mode 0
      encode_int_tile(v.data(), ws[t], hs[t], ws[t], &blobs[t]);
      if (rng() % 4 == 0 && blobs[t].size() > 1) {  // damage: a byte, or a cut
        if (rng() % 2)
          blobs[t][1 + rng() % (blobs[t].size() - 1)] ^= static_cast<uint8_t>(1u << (rng() % 8));
        else
          blobs[t].resize(1 + rng() % (blobs[t].size() - 1));
      }
    }
    const int rows_a = iter % 2 ? ha : 1 + static_cast<int>(rng() % ha);
    const int rows_b = iter % 3 ? hb : 1 + static_cast<int>(rng() % hb);
    const Decoded want_a = decode_alone(blobs[0], wa, ha, rows_a), want_b = decode_alone(blobs[1], wb, hb, rows_b);
    std::vector<int32_t> out_a(static_cast<size_t>(wa) * rows_a, 0), out_b(static_cast<size_t>(wb) * rows_b, 0);
    IntTileToDecode a{blobs[0].data(), blobs[0].size(), wa, ha, rows_a, out_a.data(), wa, {}};
    IntTileToDecode b{blobs[1].data(), blobs[1].size(), wb, hb, rows_b, out_b.data(), wb, {}};
    decode_int_tile_rows_pair(&a, &b);
    ASSERT_EQ(a.error, want_a.error) << "pair " << iter;
    ASSERT_EQ(b.error, want_b.error) << "pair " << iter;
    if (want_a.error.empty()) {
      ASSERT_EQ(out_a, want_a.values) << "pair " << iter;
    }
    if (want_b.error.empty()) {
      ASSERT_EQ(out_b, want_b.values) << "pair " << iter;
    }
    paired_errors += wa == wb && (!want_a.error.empty() || !want_b.error.empty());
  }
  EXPECT_GT(paired_errors, 50);
}

}  // namespace
}  // namespace lw::codec
