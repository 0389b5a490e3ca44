#include "io/tiff_reader.h"

#include <gtest/gtest.h>
#include <tiffio.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <typeinfo>
#include <random>
#include <string>
#include <vector>

#include "common/io_error.h"
#include "io/image_backend.h"
#include "io/image_io.h"
#include "tests/io/io_test_util.h"

namespace lw {
namespace {

// --- TIFF files written here with libtiff, every layout the reader takes ---

struct TiffSpec {
  int w = 1, h = 1, channels = 1;
  PixelType type = PixelType::kUInt8;
  int tile = 0;        // tile side (a multiple of 16), 0: strips
  int strip_rows = 1;  // rows per strip (strips)
  int compression = COMPRESSION_NONE, predictor = 1;
  bool bigtiff = false;
};

size_t bytes_of(PixelType t) { return t == PixelType::kUInt8 ? 1 : t == PixelType::kFloat ? 4 : 2; }

// Random samples of the spec's type, interleaved.
std::vector<unsigned char> random_pixels(const TiffSpec& s, std::mt19937& rng) {
  const size_t n = static_cast<size_t>(s.w) * s.h * s.channels;
  std::vector<unsigned char> px(n * bytes_of(s.type));
  for (size_t i = 0; i < n; ++i) {
    if (s.type == PixelType::kFloat) {
      const float v = std::uniform_real_distribution<float>(-1000, 1000)(rng);
      std::memcpy(px.data() + 4 * i, &v, 4);
    } else if (s.type == PixelType::kUInt8) {
      px[i] = static_cast<unsigned char>(rng());
    } else {
      const uint16_t v = static_cast<uint16_t>(rng());
      std::memcpy(px.data() + 2 * i, &v, 2);
    }
  }
  return px;
}

void write_tiff(const std::string& path, const TiffSpec& s, const std::vector<unsigned char>& px,
                int photometric = -1, int extra_samples = 0) {
  TIFF* t = TIFFOpen(path.c_str(), s.bigtiff ? "w8" : "w");
  ASSERT_TRUE(t) << path;
  const int spp = s.channels + extra_samples;
  TIFFSetField(t, TIFFTAG_IMAGEWIDTH, static_cast<uint32_t>(s.w));
  TIFFSetField(t, TIFFTAG_IMAGELENGTH, static_cast<uint32_t>(s.h));
  TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, static_cast<uint16_t>(spp));
  TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, static_cast<uint16_t>(8 * bytes_of(s.type)));
  TIFFSetField(t, TIFFTAG_SAMPLEFORMAT,
               static_cast<uint16_t>(s.type == PixelType::kInt16   ? SAMPLEFORMAT_INT
                                     : s.type == PixelType::kFloat ? SAMPLEFORMAT_IEEEFP
                                                                   : SAMPLEFORMAT_UINT));
  TIFFSetField(t, TIFFTAG_PHOTOMETRIC,
               static_cast<uint16_t>(photometric >= 0 ? photometric
                                     : s.channels == 1 ? PHOTOMETRIC_MINISBLACK
                                                       : PHOTOMETRIC_RGB));
  TIFFSetField(t, TIFFTAG_PLANARCONFIG, static_cast<uint16_t>(PLANARCONFIG_CONTIG));
  if (extra_samples > 0) {
    std::vector<uint16_t> kinds(extra_samples, EXTRASAMPLE_UNASSALPHA);
    TIFFSetField(t, TIFFTAG_EXTRASAMPLES, static_cast<uint16_t>(extra_samples), kinds.data());
  }
  TIFFSetField(t, TIFFTAG_COMPRESSION, static_cast<uint16_t>(s.compression));
  if (s.predictor > 1) TIFFSetField(t, TIFFTAG_PREDICTOR, static_cast<uint16_t>(s.predictor));
  const size_t pixel = spp * bytes_of(s.type), in_pixel = s.channels * bytes_of(s.type);
  // The pixel (x, y) of px with the extra samples zero.
  const auto at = [&](int x, int y, unsigned char* dst) {
    std::memset(dst, 0, pixel);
    std::memcpy(dst, px.data() + (static_cast<size_t>(y) * s.w + x) * in_pixel, in_pixel);
  };
  if (s.tile > 0) {
    TIFFSetField(t, TIFFTAG_TILEWIDTH, static_cast<uint32_t>(s.tile));
    TIFFSetField(t, TIFFTAG_TILELENGTH, static_cast<uint32_t>(s.tile));
    std::vector<unsigned char> tile(static_cast<size_t>(s.tile) * s.tile * pixel);
    for (int ty = 0; ty < s.h; ty += s.tile)
      for (int tx = 0; tx < s.w; tx += s.tile) {
        std::fill(tile.begin(), tile.end(), 0);
        for (int y = ty; y < std::min(s.h, ty + s.tile); ++y)
          for (int x = tx; x < std::min(s.w, tx + s.tile); ++x)
            at(x, y, tile.data() + (static_cast<size_t>(y - ty) * s.tile + (x - tx)) * pixel);
        ASSERT_GE(TIFFWriteTile(t, tile.data(), tx, ty, 0, 0), 0) << path;
      }
  } else {
    TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, static_cast<uint32_t>(s.strip_rows));
    std::vector<unsigned char> row(static_cast<size_t>(s.w) * pixel);
    for (int y = 0; y < s.h; ++y) {
      for (int x = 0; x < s.w; ++x) at(x, y, row.data() + static_cast<size_t>(x) * pixel);
      ASSERT_EQ(TIFFWriteScanline(t, row.data(), y, 0), 1) << path;
    }
  }
  TIFFClose(t);
}

TiffSpec random_spec(std::mt19937& rng) {
  TiffSpec s;
  s.w = 1 + static_cast<int>(rng() % 300);
  s.h = 1 + static_cast<int>(rng() % 300);
  s.channels = rng() % 2 ? 1 : 3;
  const PixelType types[] = {PixelType::kUInt8, PixelType::kUInt16, PixelType::kInt16, PixelType::kFloat};
  s.type = types[rng() % 4];
  s.tile = rng() % 2 ? 16 * (1 + static_cast<int>(rng() % 8)) : 0;
  s.strip_rows = 1 + static_cast<int>(rng() % 40);
  const int compressions[] = {COMPRESSION_NONE, COMPRESSION_ADOBE_DEFLATE, COMPRESSION_LZW, COMPRESSION_ZSTD};
  s.compression = compressions[rng() % 4];
  if (s.compression != COMPRESSION_NONE && rng() % 2)
    s.predictor = s.type == PixelType::kFloat ? PREDICTOR_FLOATINGPOINT : PREDICTOR_HORIZONTAL;
  s.bigtiff = rng() % 4 == 0;
  return s;
}

std::string describe(const TiffSpec& s) {
  return std::to_string(s.w) + "x" + std::to_string(s.h) + "x" + std::to_string(s.channels) + " " +
         pixel_type_name(s.type) + (s.tile ? " tile " + std::to_string(s.tile) : " strip " + std::to_string(s.strip_rows)) +
         " compression " + std::to_string(s.compression) + " predictor " + std::to_string(s.predictor) +
         (s.bigtiff ? " BigTIFF" : "");
}

// Rows [0, h) read in random bands, as `type`; whole rows of tiles for
// `whole_tiles` (OpenImageIO reads tiled files in those only).
std::vector<unsigned char> read_all(ImageFileReader& in, PixelType type, std::mt19937& rng, bool whole_tiles = false) {
  const ImageFileInfo& s = in.info();
  const size_t row = static_cast<size_t>(s.width) * s.channel_names.size() * bytes_of(type);
  const int unit = whole_tiles && s.tile_height > 0 ? s.tile_height : 1;
  std::vector<unsigned char> all(row * s.height);
  for (int y = 0; y < s.height;) {
    const int n = std::min(s.height - y, unit * (1 + static_cast<int>(rng() % (unit > 1 ? 3 : 40))));
    in.read_rows(y, y + n, type, all.data() + row * y);
    y += n;
  }
  return all;
}

// A random window of whole tile columns, rows [y0, y1): as read_tile_columns gives it.
std::vector<unsigned char> read_window(ImageFileReader& in, int y0, int y1, int x0, int x1) {
  const ImageFileInfo& s = in.info();
  std::vector<unsigned char> out(static_cast<size_t>(y1 - y0) * (x1 - x0) * s.channel_names.size() *
                                 bytes_of(s.pixel_type));
  EXPECT_TRUE(in.read_tile_columns(y0, y1, x0, x1, s.pixel_type, out.data()));
  return out;
}

// Every layout: what our reader says of the file and every sample alike
// OpenImageIO's (and the pixels written), whole rows and tile windows,
// as the file's type and as float.
TEST(TiffReader, ReadsWhatOpenImageIoReads) {
  const std::string dir = test::temp_dir("tiff_reader_oiio");
  std::mt19937 rng(20);
  for (int k = 0; k < 60; ++k) {
    const TiffSpec s = random_spec(rng);
    const std::string path = dir + "/t" + std::to_string(k) + ".tif", what = describe(s);
    SCOPED_TRACE(what);
    const std::vector<unsigned char> px = random_pixels(s, rng);
    write_tiff(path, s, px);
    const auto ours = open_tiff_file(path);
    ASSERT_TRUE(ours) << what;
    const auto oiio = image_backend().open(path);
    const ImageFileInfo &a = ours->info(), &b = oiio->info();
    EXPECT_EQ(a.width, b.width) << what;
    EXPECT_EQ(a.height, b.height) << what;
    EXPECT_EQ(a.channel_names, b.channel_names) << what;
    EXPECT_EQ(a.pixel_type, b.pixel_type) << what;
    EXPECT_EQ(a.tile_width, b.tile_width) << what;
    EXPECT_EQ(a.tile_height, b.tile_height) << what;
    EXPECT_EQ(a.declared_bytes, b.declared_bytes) << what;
    EXPECT_EQ(ours->subimages(), oiio->subimages()) << what;
    // As the file's type (OpenImageIO scales integers asked for as another
    // type; ours widens them, checked next).
    EXPECT_EQ(read_all(*ours, a.pixel_type, rng), px) << what;
    EXPECT_EQ(read_all(*oiio, a.pixel_type, rng, true), px) << what;
    const std::vector<unsigned char> floats = read_all(*ours, PixelType::kFloat, rng);
    const size_t n = px.size() / bytes_of(s.type);
    ASSERT_EQ(floats.size(), n * sizeof(float)) << what;
    for (size_t i = 0; i < n; ++i) {
      float want = 0, got = 0;
      const unsigned char* p = px.data() + i * bytes_of(s.type);
      if (s.type == PixelType::kUInt8) want = *p;
      else if (s.type == PixelType::kUInt16) want = *reinterpret_cast<const uint16_t*>(p);
      else if (s.type == PixelType::kInt16) want = *reinterpret_cast<const int16_t*>(p);
      else std::memcpy(&want, p, 4);
      std::memcpy(&got, floats.data() + i * sizeof got, sizeof got);
      ASSERT_EQ(got, want) << what << " sample " << i;
    }
    if (s.tile > 0) {
      const int tiles = (s.w + s.tile - 1) / s.tile;
      const int t0 = static_cast<int>(rng() % tiles), t1 = t0 + 1 + static_cast<int>(rng() % (tiles - t0));
      const int x0 = t0 * s.tile, x1 = std::min(s.w, t1 * s.tile);
      const int rows = (s.h + s.tile - 1) / s.tile;  // whole rows of tiles, as OpenImageIO wants them
      const int r0 = static_cast<int>(rng() % rows), r1 = r0 + 1 + static_cast<int>(rng() % (rows - r0));
      const int y0 = r0 * s.tile, y1 = std::min(s.h, r1 * s.tile);
      EXPECT_EQ(read_window(*ours, y0, y1, x0, x1), read_window(*oiio, y0, y1, x0, x1)) << what;
      // Any rows of our reader's window: the same as those rows of the whole image.
      const int a = static_cast<int>(rng() % s.h), b = a + 1 + static_cast<int>(rng() % (s.h - a));
      const std::vector<unsigned char> part = read_window(*ours, a, b, x0, x1);
      const size_t pixel = s.channels * bytes_of(s.type);
      for (int y = a; y < b; ++y)
        ASSERT_EQ(0, std::memcmp(part.data() + static_cast<size_t>(y - a) * (x1 - x0) * pixel,
                                 px.data() + (static_cast<size_t>(y) * s.w + x0) * pixel, (x1 - x0) * pixel))
            << what << " row " << y;
    } else {
      std::vector<unsigned char> out(bytes_of(s.type) * s.channels);
      EXPECT_FALSE(ours->read_tile_columns(0, 1, 0, 1, s.type, out.data())) << what;
    }
  }
}

// open_image_file takes the libtiff reader for these (the same samples
// whichever reads them: checked above).
TEST(TiffReader, IsWhatOpenImageFileGivesForGreyAndRgbTiffs) {
  const std::string dir = test::temp_dir("tiff_reader_chosen");
  std::mt19937 rng(3);
  TiffSpec s;
  s.w = 40;
  s.h = 30;
  const std::string path = dir + "/grey.tif";
  write_tiff(path, s, random_pixels(s, rng));
  const auto in = open_image_file(path), tiff = open_tiff_file(path);
  ASSERT_TRUE(tiff);
  const ImageFileReader &a = *in, &b = *tiff;
  EXPECT_EQ(typeid(a), typeid(b));
}

// Files the reader leaves to OpenImageIO: alpha, MinIsWhite, pages, 2
// channels, palettes, not a TIFF; a TIFF libtiff cannot open.
TEST(TiffReader, LeavesOtherFilesToOpenImageIo) {
  const std::string dir = test::temp_dir("tiff_reader_other");
  std::mt19937 rng(7);
  TiffSpec s;
  s.w = 33;
  s.h = 17;
  s.channels = 3;
  write_tiff(dir + "/rgba.tif", s, random_pixels(s, rng), PHOTOMETRIC_RGB, 1);
  EXPECT_FALSE(open_tiff_file(dir + "/rgba.tif"));
  s.channels = 1;
  write_tiff(dir + "/white.tif", s, random_pixels(s, rng), PHOTOMETRIC_MINISWHITE);
  EXPECT_FALSE(open_tiff_file(dir + "/white.tif"));
  write_tiff(dir + "/grey_alpha.tif", s, random_pixels(s, rng), PHOTOMETRIC_MINISBLACK, 1);
  EXPECT_FALSE(open_tiff_file(dir + "/grey_alpha.tif"));
  {  // two pages
    TIFF* t = TIFFOpen((dir + "/pages.tif").c_str(), "w");
    ASSERT_TRUE(t);
    std::vector<unsigned char> row(s.w, 9);
    for (int page = 0; page < 2; ++page) {
      TIFFSetField(t, TIFFTAG_IMAGEWIDTH, static_cast<uint32_t>(s.w));
      TIFFSetField(t, TIFFTAG_IMAGELENGTH, static_cast<uint32_t>(s.h));
      TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, static_cast<uint16_t>(1));
      TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, static_cast<uint16_t>(8));
      TIFFSetField(t, TIFFTAG_PHOTOMETRIC, static_cast<uint16_t>(PHOTOMETRIC_MINISBLACK));
      for (int y = 0; y < s.h; ++y) ASSERT_EQ(TIFFWriteScanline(t, row.data(), y, 0), 1);
      TIFFWriteDirectory(t);
    }
    TIFFClose(t);
  }
  EXPECT_FALSE(open_tiff_file(dir + "/pages.tif"));
  EXPECT_TRUE(open_image_file(dir + "/pages.tif"));  // OpenImageIO's
  std::ofstream(dir + "/not.tif") << "P5 1 1 255\n";
  EXPECT_FALSE(open_tiff_file(dir + "/not.tif"));
  std::ofstream(dir + "/header.tif") << std::string("II*\0\x08\0\0\0\xff\xff", 10);
  EXPECT_FALSE(open_tiff_file(dir + "/header.tif"));
  EXPECT_FALSE(open_tiff_file(dir + "/missing.tif"));
}

// A file cut short: a one-line error naming the file and the rows, no crash.
TEST(TiffReader, TruncatedFileIsAnErrorNamingIt) {
  const std::string dir = test::temp_dir("tiff_reader_cut");
  std::mt19937 rng(11);
  for (int tile : {0, 32}) {
    TiffSpec s;
    s.w = 200;
    s.h = 150;
    s.tile = tile;
    s.strip_rows = 8;
    s.compression = COMPRESSION_ADOBE_DEFLATE;
    const std::string path = dir + "/cut" + std::to_string(tile) + ".tif";
    write_tiff(path, s, random_pixels(s, rng));
    // The second strip or tile's deflate stream zeroed: not deflate any more.
    uint64_t at = 0, count = 0;
    {
      TIFF* t = TIFFOpen(path.c_str(), "r");
      ASSERT_TRUE(t);
      at = TIFFGetStrileOffset(t, 1);
      count = TIFFGetStrileByteCount(t, 1);
      TIFFClose(t);
    }
    ASSERT_GT(count, 0u);
    {
      std::fstream f(path, std::ios::binary | std::ios::in | std::ios::out);
      f.seekp(static_cast<std::streamoff>(at));
      const std::string zeros(count, '\0');
      f.write(zeros.data(), static_cast<std::streamsize>(zeros.size()));
    }
    const auto in = open_tiff_file(path);
    ASSERT_TRUE(in) << path;
    std::vector<unsigned char> rows(static_cast<size_t>(s.w) * s.h);
    try {
      in->read_rows(0, s.h, PixelType::kUInt8, rows.data());
      FAIL() << "no error for " << path;
    } catch (const IoError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(path), std::string::npos) << m;
      EXPECT_NE(m.find("cannot read rows"), std::string::npos) << m;
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
  }
}

// The file is read, not memory-mapped: mapped pages count in the process's
// resident memory as they are read, so a build of a 1 GiB TIFF peaked at
// the file's size instead of its bands'.
TEST(TiffReader, ReadsTheFileWithoutMappingIt) {
  const std::string dir = test::temp_dir("tiff_reader_unmapped");
  std::mt19937 rng(13);
  for (int tile : {0, 32}) {
    TiffSpec s;
    s.w = 300;
    s.h = 200;
    s.tile = tile;
    const std::string path = dir + "/in" + std::to_string(tile) + ".tif";
    write_tiff(path, s, random_pixels(s, rng));
    const auto in = open_tiff_file(path);
    ASSERT_TRUE(in) << path;
    std::vector<unsigned char> rows(static_cast<size_t>(s.w) * s.h);
    in->read_rows(0, s.h, PixelType::kUInt8, rows.data());
    std::ifstream maps("/proc/self/maps");
    std::string line;
    while (std::getline(maps, line)) EXPECT_EQ(line.find(path), std::string::npos) << line;
  }
}

}  // namespace
}  // namespace lw
