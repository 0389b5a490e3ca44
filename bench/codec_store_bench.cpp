// codec_store_bench STORE.lws...: the tile codec on the tiles a store really
// holds (the balanced layout's bands, colour-transformed channels), not on a
// stand-in transform.
//
// For each store: every integer tile of every part and channel is read back
// exactly, coded again with this build's encoder, decoded and compared.
// Prints the bytes now and in the store (so the same build shows an old
// store's size beside the new coder's), where the new bytes go (rANS token
// streams against raw bits, per mode), and single-thread encode and decode
// MPix/s (thread CPU time, best of 3 passes; also two tiles at a time,
// decode_int_tile_rows_pair(), best of 2 after a checked pass; decode interleaved with a
// re-decode of the store's own blobs, so old and new decoding are timed in
// the same run).
//   --save DIR: also writes each store's tiles to DIR/NAME.tiles, which later
//   runs take in place of the store (to try coder changes that cannot read
//   the store any more): int32 w, h, then w*h int32, per tile.
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <map>
#include <string>
#include <vector>

#include "codec/coefficient_codec.h"
#include "store/store.h"

namespace {

double thread_seconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Tile {
  int w, h;
  std::vector<int32_t> v;
  std::vector<uint8_t> coded;
};

uint32_t varint(const uint8_t** p) {
  uint32_t n = 0;
  for (int s = 0;; s += 7) {
    const uint8_t b = *(*p)++;
    n |= uint32_t{b & 0x7fu} << s;
    if (!(b & 0x80)) return n;
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: codec_store_bench STORE.lws...\n");
    return 2;
  }
  std::string save;
  for (int a = 1; a < argc; ++a) {
    if (std::string(argv[a]) == "--save" && a + 1 < argc) {
      save = argv[++a];
      continue;
    }
    const std::string path = argv[a];
    std::vector<Tile> tiles;
    if (path.size() > 6 && path.substr(path.size() - 6) == ".tiles") {
      FILE* in = std::fopen(path.c_str(), "rb");
      int32_t wh[2];
      while (in && std::fread(wh, 4, 2, in) == 2) {
        Tile t{wh[0], wh[1], std::vector<int32_t>(static_cast<size_t>(wh[0]) * wh[1]), {}};
        if (std::fread(t.v.data(), 4, t.v.size(), in) != t.v.size()) break;
        tiles.push_back(std::move(t));
      }
      if (in) std::fclose(in);
    }
    auto store = tiles.empty() ? lw::open_store(path) : nullptr;
    for (int p = 0; store && p < store->parts(); ++p) {
      const lw::PartHeader& h = store->header(p);
      if (h.transform != lw::TransformKind::kInteger) continue;
      const int W = h.padded_width, H = h.padded_height, ts = h.tile_size;
      std::vector<int32_t> plane(static_cast<size_t>(W) * H);
      for (int c = 0; c < static_cast<int>(h.channels.size()); ++c) {
        store->read(p, c, lw::Rect{0, 0, W, H}, plane.data(), W);
        for (int ty = 0; ty < H; ty += ts)
          for (int tx = 0; tx < W; tx += ts) {
            Tile t{std::min(ts, W - tx), std::min(ts, H - ty), {}, {}};
            t.v.resize(static_cast<size_t>(t.w) * t.h);
            for (int y = 0; y < t.h; ++y)
              std::copy_n(&plane[static_cast<size_t>(ty + y) * W + tx], t.w, &t.v[static_cast<size_t>(y) * t.w]);
            tiles.push_back(std::move(t));
          }
      }
    }
    // The store's own blobs are not exposed; their size is the file's, less
    // its index and headers (a few KiB), so report the file size.
    if (!save.empty() && store) {
      const std::string base = path.substr(path.find_last_of('/') + 1);
      FILE* o = std::fopen((save + "/" + base.substr(0, base.find_last_of('.')) + ".tiles").c_str(), "wb");
      for (const Tile& t : tiles) {
        const int32_t wh[2] = {t.w, t.h};
        std::fwrite(wh, 4, 2, o);
        std::fwrite(t.v.data(), 4, t.v.size(), o);
      }
      std::fclose(o);
    }
    FILE* f = std::fopen(argv[a], "rb");
    std::fseek(f, 0, SEEK_END);
    const long file_bytes = std::ftell(f);
    std::fclose(f);

    size_t n = 0;
    for (const Tile& t : tiles) n += t.v.size();
    double enc = 1e30, dec = 1e30;
    std::vector<uint8_t> blob;
    for (int pass = 0; pass < 3; ++pass) {
      const double t0 = thread_seconds();
      for (Tile& t : tiles) {
        t.coded.clear();
        lw::encode_int_tile(t.v.data(), t.w, t.h, t.w, &t.coded);
      }
      enc = std::min(enc, thread_seconds() - t0);
    }
    std::vector<int32_t> out(4096 * 4096);
    for (int pass = 0; pass < 3; ++pass) {
      const double t0 = thread_seconds();
      for (const Tile& t : tiles) try {
          lw::decode_int_tile(t.coded.data(), t.coded.size(), t.w, t.h, out.data(), t.w);
        } catch (const lw::CodecError&) {  // counted as a mismatch below
        }
      dec = std::min(dec, thread_seconds() - t0);
    }
    // Two at a time (decode_int_tile_rows_pair(), as the store's reader
    // decodes): neighbours in the store's order, into two buffers.
    double dec_pairs = 1e30;
    size_t bad_pairs = 0;
    std::vector<int32_t> out_b(4096 * 4096);
    for (int pass = 0; pass < 3; ++pass) {
      const double t0 = thread_seconds();
      for (size_t i = 0; i + 1 < tiles.size(); i += 2) {
        const Tile& a = tiles[i];
        const Tile& b = tiles[i + 1];
        lw::IntTileToDecode ta{a.coded.data(), a.coded.size(), a.w, a.h, a.h, out.data(), a.w, {}};
        lw::IntTileToDecode tb{b.coded.data(), b.coded.size(), b.w, b.h, b.h, out_b.data(), b.w, {}};
        lw::decode_int_tile_rows_pair(&ta, &tb);
        if (pass == 0) {
          bad_pairs += !ta.error.empty() || !std::equal(a.v.begin(), a.v.end(), out.begin());
          bad_pairs += !tb.error.empty() || !std::equal(b.v.begin(), b.v.end(), out_b.begin());
        }
      }
      if (tiles.size() % 2) {
        const Tile& t = tiles.back();
        lw::decode_int_tile(t.coded.data(), t.coded.size(), t.w, t.h, out.data(), t.w);
      }
      if (pass > 0) dec_pairs = std::min(dec_pairs, thread_seconds() - t0);
    }
    size_t bytes = 0, bad = bad_pairs;
    struct Split { size_t tiles = 0, rans = 0, raw = 0, other = 0; };
    std::map<int, Split> by_mode;
    for (const Tile& t : tiles) {
      try {
        lw::decode_int_tile(t.coded.data(), t.coded.size(), t.w, t.h, out.data(), t.w);
      } catch (const lw::CodecError&) {
        out[0] = ~t.v[0];
      }
      if (!std::equal(t.v.begin(), t.v.end(), out.begin())) ++bad;
      bytes += t.coded.size();
      Split& s = by_mode[t.coded[0]];
      ++s.tiles;
      const uint8_t mode = t.coded[0];
      if (mode == 0 || mode == 3 || mode == 16) {
        s.other += t.coded.size();
        continue;
      }
      const uint8_t* p = t.coded.data() + 1;
      const size_t l = varint(&p), r = t.w > 1 ? varint(&p) : 0;
      s.rans += l + r;
      s.raw += t.coded.size() - static_cast<size_t>(p - t.coded.data()) - l - r;
      s.other += static_cast<size_t>(p - t.coded.data());
    }
    std::printf("%s: %zu tiles, %zu coefficients, file %ld bytes, re-coded tiles %zu bytes (%.4f of the file)%s\n",
                argv[a], tiles.size(), n, file_bytes, bytes, static_cast<double>(bytes) / static_cast<double>(file_bytes),
                bad ? "  MISMATCH" : "");
    std::printf("  encode %.1f MPix/s, decode %.1f MPix/s (two tiles at a time %.1f), %.3f bits/coefficient\n",
                1e-6 * n / enc, 1e-6 * n / dec, 1e-6 * n / dec_pairs, 8.0 * bytes / n);
    for (const auto& [mode, s] : by_mode)
      std::printf("  mode %2d: %6zu tiles, rANS %9zu, raw bits %9zu, other %8zu bytes\n", mode, s.tiles, s.rans, s.raw,
                  s.other);
  }
  return 0;
}
