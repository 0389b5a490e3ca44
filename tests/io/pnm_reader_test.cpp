#include "io/pnm_reader.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "common/io_error.h"
#include "io/image_backend.h"
#include "tests/io/io_test_util.h"

namespace lw {
namespace {

// A PGM (1 channel) or PPM (3) of w x h random samples below maxval + 1,
// binary (P5/P6, 16-bit big-endian past 255) or plain (P2/P3, decimal).
// The samples written go to *samples when given.
std::string write_pnm(const std::string& path, int w, int h, int channels, int maxval, bool plain, std::mt19937& rng,
                      std::vector<int>* samples = nullptr) {
  const char magic = channels == 1 ? (plain ? '2' : '5') : (plain ? '3' : '6');
  std::string out = std::string("P") + magic + "\n# a comment\n" + std::to_string(w) + " " + std::to_string(h) + "\n" +
                    std::to_string(maxval) + "\n";
  std::uniform_int_distribution<int> u(0, maxval);
  for (int i = 0; i < w * h * channels; ++i) {
    const int v = u(rng);
    if (samples) samples->push_back(v);
    if (plain) out += std::to_string(v) + (i % 17 == 16 ? "\n" : " ");
    else if (maxval < 256) out += static_cast<char>(v);
    else out += {static_cast<char>(v >> 8), static_cast<char>(v & 255)};
  }
  std::ofstream(path, std::ios::binary) << out;
  return out;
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

// Over random sizes, both channel counts and both encodings: the same
// sizes, channel names, type and samples as OpenImageIO's reader; asked for
// float, the same samples as floats.
TEST(PnmReader, ReadsWhatOpenImageIoReads) {
  const std::string dir = test::temp_dir("pnm_reader");
  std::mt19937 rng(11);
  for (int trial = 0; trial < 24; ++trial) {
    const int w = 1 + static_cast<int>(rng() % 70), h = 1 + static_cast<int>(rng() % 70);
    const int channels = trial % 2 ? 3 : 1, maxval = 255;
    const bool plain = trial % 4 >= 2;
    const std::string path = dir + "/in" + std::to_string(trial) + (channels == 1 ? ".pgm" : ".ppm");
    write_pnm(path, w, h, channels, maxval, plain, rng);
    const std::string what = path + " " + std::to_string(w) + "x" + std::to_string(h);
    const auto ours = open_pnm_file(path);
    ASSERT_TRUE(ours) << what;
    const auto oiio = image_backend().open(path);
    EXPECT_EQ(ours->info().width, oiio->info().width) << what;
    EXPECT_EQ(ours->info().height, oiio->info().height) << what;
    EXPECT_EQ(ours->info().channel_names, oiio->info().channel_names) << what;
    EXPECT_EQ(ours->info().pixel_type, oiio->info().pixel_type) << what;
    EXPECT_EQ(ours->info().declared_bytes, oiio->info().declared_bytes) << what;
    const std::vector<unsigned char> native = read_all(*ours, PixelType::kUInt8, rng);
    EXPECT_EQ(native, read_all(*oiio, PixelType::kUInt8, rng)) << what;
    const std::vector<unsigned char> floats = read_all(*ours, PixelType::kFloat, rng);  // from the top again
    ASSERT_EQ(floats.size(), native.size() * sizeof(float));
    for (size_t i = 0; i < native.size(); ++i) {
      float v;
      std::memcpy(&v, floats.data() + i * sizeof(float), sizeof v);
      ASSERT_EQ(v, static_cast<float>(native[i])) << what << " sample " << i;
    }
    // Rows again from the top: the reader starts the file over.
    std::vector<unsigned char> again(static_cast<size_t>(ours->info().width) * channels);
    std::vector<unsigned char> first(again.size());
    oiio->read_rows(0, 1, ours->info().pixel_type, first.data());
    ours->read_rows(0, 1, ours->info().pixel_type, again.data());
    EXPECT_EQ(again, first) << what;
  }
}

// 16-bit files (maxval 65535), binary and plain, over random sizes: the
// samples exactly as written, as uint16 and as float. (OpenImageIO 2.4 gives
// some of them 1 too low, so it cannot be the reference here.)
TEST(PnmReader, ReadsSixteenBitSamplesAsWritten) {
  const std::string dir = test::temp_dir("pnm_reader16");
  std::mt19937 rng(5);
  for (int trial = 0; trial < 16; ++trial) {
    const int w = 1 + static_cast<int>(rng() % 50), h = 1 + static_cast<int>(rng() % 50);
    const int channels = trial % 2 ? 3 : 1;
    const std::string path = dir + "/in" + std::to_string(trial) + (channels == 1 ? ".pgm" : ".ppm");
    std::vector<int> written;
    write_pnm(path, w, h, channels, 65535, trial % 4 >= 2, rng, &written);
    const std::string what = path + " " + std::to_string(w) + "x" + std::to_string(h);
    const auto in = open_pnm_file(path);
    ASSERT_TRUE(in) << what;
    EXPECT_EQ(in->info().pixel_type, PixelType::kUInt16) << what;
    EXPECT_EQ(in->info().declared_bytes, 2.0 * w * h * channels) << what;
    const std::vector<unsigned char> native = read_all(*in, PixelType::kUInt16, rng);
    const std::vector<unsigned char> floats = read_all(*in, PixelType::kFloat, rng);
    ASSERT_EQ(native.size(), written.size() * 2) << what;
    for (size_t i = 0; i < written.size(); ++i) {
      uint16_t v;
      float f;
      std::memcpy(&v, native.data() + 2 * i, 2);
      std::memcpy(&f, floats.data() + 4 * i, 4);
      ASSERT_EQ(v, written[i]) << what << " sample " << i;
      ASSERT_EQ(f, static_cast<float>(written[i])) << what << " sample " << i;
    }
  }
}

// Files whose reading OpenImageIO does differently (it rescales other
// maxvals), or that are not PGM/PPM, are left to it; a PGM/PPM cut short
// is an error naming the file, not a crash or an exit.
TEST(PnmReader, LeavesOtherFilesAndRefusesTruncatedOnes) {
  const std::string dir = test::temp_dir("pnm_reader_other");
  std::mt19937 rng(3);
  write_pnm(dir + "/m100.pgm", 8, 8, 1, 100, false, rng);
  EXPECT_EQ(open_pnm_file(dir + "/m100.pgm"), nullptr);
  std::ofstream(dir + "/pbm.pbm", std::ios::binary) << "P4\n8 1\n\xAA";
  EXPECT_EQ(open_pnm_file(dir + "/pbm.pbm"), nullptr);
  std::ofstream(dir + "/text.ppm", std::ios::binary) << "hello";
  EXPECT_EQ(open_pnm_file(dir + "/text.ppm"), nullptr);
  EXPECT_EQ(open_pnm_file(dir + "/missing.ppm"), nullptr);

  const std::string whole = write_pnm(dir + "/full.ppm", 40, 30, 3, 255, false, rng);
  for (const size_t keep : {whole.size() / 2, whole.size() - 1}) {
    const std::string cut = dir + "/cut.ppm";
    std::ofstream(cut, std::ios::binary) << whole.substr(0, keep);
    const auto in = open_pnm_file(cut);
    ASSERT_TRUE(in);
    std::vector<unsigned char> all(40 * 30 * 3);
    try {
      in->read_rows(0, 30, PixelType::kUInt8, all.data());
      FAIL() << "a PPM cut at " << keep << " bytes was read";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(cut), std::string::npos) << e.what();
    }
  }
  std::ofstream(dir + "/bad.pgm", std::ios::binary) << "P5\n-3 x\n255\n";
  EXPECT_THROW(open_pnm_file(dir + "/bad.pgm"), IoError);
}

}  // namespace
}  // namespace lw
