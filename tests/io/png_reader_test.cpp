#include "io/png_reader.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "common/io_error.h"
#include "io/image_backend.h"
#include "io/image_io.h"
#include "tests/io/io_test_util.h"

namespace lw {
namespace {

// --- PNG files written here, byte by byte (zlib for IDAT and the CRCs) ----

void put32(std::string* s, uint32_t v) {
  for (int k = 3; k >= 0; --k) s->push_back(static_cast<char>(v >> (8 * k)));
}
void chunk(std::string* png, const char* type, const std::string& data) {
  put32(png, static_cast<uint32_t>(data.size()));
  const std::string body = type + data;
  png->append(body);
  put32(png, static_cast<uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size()))));
}

struct PngSpec {
  int w = 1, h = 1, bits = 8, color_type = 2;  // 0 grey, 2 RGB, 3 palette, 4 grey+alpha, 6 RGBA
  int interlace = 0;
  bool trns = false, gama = false;
};
int channels_of(int color_type) { return color_type == 0 || color_type == 3 ? 1 : color_type == 4 ? 2 : color_type == 2 ? 3 : 4; }

// w x h random samples (*samples, big-endian bytes for 16 bits), each row
// with a random filter type (0-4), so that libpng undoes every filter.
std::string make_png(const PngSpec& s, std::mt19937& rng, std::vector<int>* samples) {
  const int c = channels_of(s.color_type), bpp = std::max(1, c * s.bits / 8);
  const size_t row = (static_cast<size_t>(s.w) * c * s.bits + 7) / 8;
  std::vector<uint8_t> raw, prev(row, 0), cur(row);
  std::uniform_int_distribution<int> u(0, (1 << s.bits) - 1);
  for (int y = 0; y < s.h; ++y) {
    std::fill(cur.begin(), cur.end(), 0);
    for (int i = 0; i < s.w * c; ++i) {
      const int v = s.color_type == 3 ? u(rng) % 4 : u(rng);
      samples->push_back(v);
      if (s.bits == 16) {
        cur[2 * i] = static_cast<uint8_t>(v >> 8);
        cur[2 * i + 1] = static_cast<uint8_t>(v);
      } else if (s.bits == 8) {
        cur[i] = static_cast<uint8_t>(v);
      } else {  // packed, the first sample in the high bits
        const int per_byte = 8 / s.bits;
        cur[i / per_byte] |= static_cast<uint8_t>(v << (8 - s.bits * (i % per_byte + 1)));
      }
    }
    const int filter = static_cast<int>(rng() % 5);
    raw.push_back(static_cast<uint8_t>(filter));
    for (size_t i = 0; i < row; ++i) {
      const int a = i >= static_cast<size_t>(bpp) ? cur[i - bpp] : 0, b = prev[i],
                cc = i >= static_cast<size_t>(bpp) ? prev[i - bpp] : 0;
      int pred = 0;
      if (filter == 1) pred = a;
      if (filter == 2) pred = b;
      if (filter == 3) pred = (a + b) / 2;
      if (filter == 4) {
        const int p = a + b - cc, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - cc);
        pred = pa <= pb && pa <= pc ? a : pb <= pc ? b : cc;
      }
      raw.push_back(static_cast<uint8_t>(cur[i] - pred));
    }
    prev = cur;
  }
  std::string png = "\x89PNG\r\n\x1a\n";
  std::string ihdr;
  put32(&ihdr, static_cast<uint32_t>(s.w));
  put32(&ihdr, static_cast<uint32_t>(s.h));
  ihdr += {static_cast<char>(s.bits), static_cast<char>(s.color_type), 0, 0, static_cast<char>(s.interlace)};
  chunk(&png, "IHDR", ihdr);
  if (s.gama) {
    std::string g;
    put32(&g, 45455);
    chunk(&png, "gAMA", g);
  }
  if (s.color_type == 3) chunk(&png, "PLTE", std::string("\0\0\0\x40\x40\x40\x80\x80\x80\xff\xff\xff", 12));
  if (s.trns) chunk(&png, "tRNS", s.color_type == 3 ? std::string("\x80", 1) : std::string(s.color_type == 0 ? 2 : 6, '\0'));
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::string z(size, '\0');
  compress2(reinterpret_cast<Bytef*>(z.data()), &size, raw.data(), static_cast<uLong>(raw.size()), 6);
  z.resize(size);
  chunk(&png, "IDAT", z);
  chunk(&png, "IEND", "");
  return png;
}

// Rows [0, h) read in random bands, as `type`.
std::vector<unsigned char> read_all(ImageFileReader& in, PixelType type, std::mt19937& rng) {
  const ImageFileInfo& s = in.info();
  const size_t bytes = is_integer(type) ? pixel_type_bits(type) / 8 : sizeof(float);
  const size_t row = static_cast<size_t>(s.width) * s.channel_names.size() * bytes;
  std::vector<unsigned char> all(row * s.height);
  for (int y = 0; y < s.height;) {
    const int n = std::min(s.height - y, 1 + static_cast<int>(rng() % 9));
    in.read_rows(y, y + n, type, all.data() + row * y);
    y += n;
  }
  return all;
}

// Everything our reader and OpenImageIO's say of `path`, and every sample
// as the file's type, alike (OpenImageIO scales integers asked for as
// another type; ours gives the samples themselves, checked elsewhere).
void expect_same_as_oiio(const std::string& path, std::mt19937& rng) {
  const auto ours = open_png_file(path);
  ASSERT_TRUE(ours) << path;
  const auto oiio = image_backend().open(path);
  EXPECT_EQ(ours->info().width, oiio->info().width) << path;
  EXPECT_EQ(ours->info().height, oiio->info().height) << path;
  EXPECT_EQ(ours->info().channel_names, oiio->info().channel_names) << path;
  EXPECT_EQ(ours->info().pixel_type, oiio->info().pixel_type) << path;
  EXPECT_EQ(ours->info().declared_bytes, oiio->info().declared_bytes) << path;
  const PixelType t = ours->info().pixel_type;
  EXPECT_EQ(read_all(*ours, t, rng), read_all(*oiio, t, rng)) << path;
  // Read again from the top, as float: the same samples.
  const std::vector<unsigned char> native = read_all(*ours, t, rng);
  const std::vector<unsigned char> floats = read_all(*ours, PixelType::kFloat, rng);
  const size_t bytes = t == PixelType::kUInt16 ? 2 : 1, n = native.size() / bytes;
  ASSERT_EQ(floats.size(), n * sizeof(float)) << path;
  for (size_t i = 0; i < n; ++i) {
    uint16_t u = native[i];
    if (bytes == 2) std::memcpy(&u, native.data() + 2 * i, 2);
    float v;
    std::memcpy(&v, floats.data() + i * sizeof v, sizeof v);
    ASSERT_EQ(v, static_cast<float>(u)) << path << " sample " << i;
  }
}

// Random images written by OpenImageIO (libpng's own filter choices), grey
// and RGB, 8 and 16 bits, over random sizes: what OpenImageIO reads.
TEST(PngReader, ReadsWhatOpenImageIoReadsFromItsOwnFiles) {
  const std::string dir = test::temp_dir("png_reader_oiio");
  std::mt19937 rng(3);
  for (int trial = 0; trial < 24; ++trial) {
    const int w = 1 + static_cast<int>(rng() % 90), h = 1 + static_cast<int>(rng() % 60);
    const std::vector<std::string> ch = trial % 2 ? std::vector<std::string>{"R", "G", "B"} : std::vector<std::string>{"Y"};
    const PixelType t = trial % 4 >= 2 ? PixelType::kUInt16 : PixelType::kUInt8;
    const std::string path = dir + "/in" + std::to_string(trial) + ".png";
    write_image(path, test::noise_image(w, h, ch, t, 100 + trial), t);
    expect_same_as_oiio(path, rng);
  }
}

// Files written here, every row with a random filter, some with a gAMA
// chunk: the samples as written, and what OpenImageIO reads.
TEST(PngReader, ReadsTheSamplesWrittenAndWhatOpenImageIoReads) {
  const std::string dir = test::temp_dir("png_reader_raw");
  std::mt19937 rng(7);
  for (int trial = 0; trial < 32; ++trial) {
    PngSpec s;
    s.w = 1 + static_cast<int>(rng() % 70);
    s.h = 1 + static_cast<int>(rng() % 50);
    s.color_type = trial % 2 ? 2 : 0;
    s.bits = trial % 4 >= 2 ? 16 : 8;
    s.gama = trial % 8 >= 4;
    std::vector<int> written;
    const std::string path = dir + "/in" + std::to_string(trial) + ".png";
    std::ofstream(path, std::ios::binary) << make_png(s, rng, &written);
    const auto in = open_png_file(path);
    ASSERT_TRUE(in) << path;
    const std::vector<unsigned char> f = read_all(*in, PixelType::kFloat, rng);
    ASSERT_EQ(f.size(), written.size() * sizeof(float)) << path;
    for (size_t i = 0; i < written.size(); ++i) {
      float v;
      std::memcpy(&v, f.data() + i * sizeof v, sizeof v);
      ASSERT_EQ(v, static_cast<float>(written[i])) << path << " sample " << i;
    }
    expect_same_as_oiio(path, rng);
  }
}

// Palette, alpha, tRNS, 1/2/4-bit and interlaced files are not taken (they
// stay with OpenImageIO, which open_image_file then uses); other files are
// not PNGs at all.
TEST(PngReader, LeavesOtherPngsToOpenImageIo) {
  const std::string dir = test::temp_dir("png_reader_other");
  std::mt19937 rng(9);
  const PngSpec others[] = {
      {5, 4, 8, 3, 0, false, false},  {5, 4, 8, 4, 0, false, false}, {5, 4, 16, 6, 0, false, false},
      {5, 4, 8, 2, 0, true, false},   {5, 4, 16, 0, 0, true, false}, {5, 4, 4, 0, 0, false, false},
      {5, 4, 8, 3, 0, true, false}};
  int k = 0;
  for (const PngSpec& s : others) {
    std::vector<int> written;
    const std::string path = dir + "/other" + std::to_string(k++) + ".png";
    std::ofstream(path, std::ios::binary) << make_png(s, rng, &written);
    EXPECT_FALSE(open_png_file(path)) << path;
    EXPECT_NO_THROW(open_image_file(path)) << path;
  }
  const std::string ppm = dir + "/a.ppm";
  std::ofstream(ppm, std::ios::binary) << "P6\n1 1\n255\nabc";
  EXPECT_FALSE(open_png_file(ppm));
  EXPECT_FALSE(open_png_file(dir + "/missing.png"));
}

// PNGs with alpha go to OpenImageIO, which must give the samples as the
// file holds them, colour not multiplied by alpha: a store built from an
// RGBA PNG gives its pixels back (io/oiio_backend.cpp).
TEST(PngReader, AlphaPngsThroughOpenImageIoReadAsWritten) {
  const std::string dir = test::temp_dir("png_reader_alpha");
  std::mt19937 rng(11);
  for (int trial = 0; trial < 8; ++trial) {
    PngSpec s;
    s.w = 1 + static_cast<int>(rng() % 40);
    s.h = 1 + static_cast<int>(rng() % 30);
    s.color_type = trial % 2 ? 6 : 4;
    s.bits = trial % 4 >= 2 ? 16 : 8;
    std::vector<int> written;
    const std::string path = dir + "/alpha" + std::to_string(trial) + ".png";
    std::ofstream(path, std::ios::binary) << make_png(s, rng, &written);
    ASSERT_FALSE(open_png_file(path)) << path;
    const auto in = open_image_file(path);
    const bool wide = s.bits == 16;
    const std::vector<unsigned char> f = read_all(*in, wide ? PixelType::kUInt16 : PixelType::kUInt8, rng);
    ASSERT_EQ(f.size(), written.size() * (wide ? 2 : 1)) << path;
    for (size_t i = 0; i < written.size(); ++i) {
      uint16_t v = f[i];
      if (wide) std::memcpy(&v, f.data() + 2 * i, 2);
      ASSERT_EQ(v, written[i]) << path << " sample " << i;
    }
  }
}

// A cut or damaged file: one line naming the file and the reason, as
// IoError, from the header or from the rows; never a crash.
TEST(PngReader, DamageGivesOneLineNamingTheFile) {
  const std::string dir = test::temp_dir("png_reader_bad");
  std::mt19937 rng(13);
  PngSpec s;
  s.w = 300;
  s.h = 200;
  std::vector<int> written;
  const std::string whole = make_png(s, rng, &written);
  const auto expect_error = [&](const std::string& name, const std::string& bytes, bool at_open) {
    const std::string path = dir + "/" + name;
    std::ofstream(path, std::ios::binary) << bytes;
    try {
      auto in = open_png_file(path);
      ASSERT_TRUE(in) << name;
      EXPECT_FALSE(at_open) << name;
      std::vector<uint8_t> all(whole.size() * 4 + 300 * 200 * 3);
      in->read_rows(0, 200, PixelType::kUInt8, all.data());
      ADD_FAILURE() << name << ": no error";
    } catch (const IoError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(path + ": ", 0), 0u) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  };
  expect_error("cut_rows.png", whole.substr(0, whole.size() / 2), false);
  expect_error("cut_header.png", whole.substr(0, 20), true);
  std::string crc = whole;
  crc[30] ^= 0x55;  // inside IHDR's width: its CRC no longer matches
  expect_error("bad_crc.png", crc, true);
  std::string zdata = whole;
  for (size_t i = whole.size() / 2; i < whole.size() / 2 + 64; ++i) zdata[i] = static_cast<char>(rng());
  expect_error("bad_idat.png", zdata, false);
}

}  // namespace
}  // namespace lw
