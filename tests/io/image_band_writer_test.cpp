#include "io/image_band_writer.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <random>

#include "common/io_error.h"
#include "io/image_io.h"
#include "tests/io/io_test_util.h"

namespace lw {
namespace {

std::string bytes_of(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// Rows [y0, y0 + rows) of `img`.
Image rows_of(const Image& img, int y0, int rows) {
  Image band;
  band.width = img.width;
  band.height = rows;
  band.channel_names = img.channel_names;
  band.pixel_type = img.pixel_type;
  for (int c = 0; c < img.channels(); ++c)
    band.planes.insert(band.planes.end(), img.plane(c) + static_cast<size_t>(y0) * img.width,
                       img.plane(c) + static_cast<size_t>(y0 + rows) * img.width);
  return band;
}

// Written by bands of random heights, every format and sample type gives
// the file write_image gives from the whole image: byte for byte, so the
// samples, channel names, compression and GeoTIFF tags are all the same.
TEST(ImageBandWriter, BandsWriteTheFileWriteImageWrites) {
  const std::string dir = test::temp_dir("band_writer");
  std::mt19937 rng(7);
  GeoReference geo;
  geo.valid = true;
  geo.transform = {500000, 10, 0, 4650000, 0, -10};
  geo.keys = {{1024, "GTModelTypeGeoKey", GeoKey::kShort, "1"}, {3072, "ProjectedCSTypeGeoKey", GeoKey::kShort, "32633"}};
  const struct {
    const char* ext;
    PixelType type;
  } cases[] = {{"tif", PixelType::kUInt8},  {"tif", PixelType::kUInt16}, {"tif", PixelType::kFloat},
               {"png", PixelType::kUInt8},  {"png", PixelType::kUInt16}, {"exr", PixelType::kUInt8},
               {"exr", PixelType::kHalf},   {"exr", PixelType::kFloat},  {"pgm", PixelType::kUInt8}};
  for (const auto& k : cases) {
    for (int channels : {1, 3}) {
      if (std::string(k.ext) == "pgm" && channels == 3) continue;
      const std::string what = std::string(k.ext) + " " + pixel_type_name(k.type) + " x" + std::to_string(channels);
      const int w = 1 + static_cast<int>(rng() % 90), h = 1 + static_cast<int>(rng() % 90);
      const std::vector<std::string> names = channels == 1 ? std::vector<std::string>{"Y"} : std::vector<std::string>{"R", "G", "B"};
      Image img = test::noise_image(w, h, names, is_integer(k.type) ? k.type : PixelType::kFloat, rng());
      for (size_t i = 0; i < img.planes.size(); i += 7) img.planes[i] += 0.4f;  // rounding, as write_image rounds
      const std::string whole = dir + "/whole." + k.ext, banded = dir + "/banded." + k.ext;
      write_image(whole, img, k.type, &geo);
      ImageBandWriter out(banded, w, h, names, k.type, &geo);
      for (int y0 = 0; y0 < h;) {
        const int rows = std::min(h - y0, 1 + static_cast<int>(rng() % 20));
        out.write(rows_of(img, y0, rows));
        y0 += rows;
      }
      out.commit();
      EXPECT_EQ(bytes_of(whole), bytes_of(banded)) << what;
      EXPECT_FALSE(test::has_temporaries(dir)) << what;
    }
  }
}

// A writer given up on (an error before commit) leaves nothing behind; so
// does a commit with rows missing, which is an error.
TEST(ImageBandWriter, NoHalfWrittenOutput) {
  const std::string dir = test::temp_dir("band_writer_abort");
  const Image img = test::noise_image(16, 16, {"Y"}, PixelType::kUInt8, 1);
  for (const char* ext : {"tif", "exr", "png"}) {
    const std::string path = dir + "/out." + ext;
    {
      ImageBandWriter out(path, 16, 16, {"Y"}, PixelType::kUInt8);
      out.write(rows_of(img, 0, 8));
      EXPECT_THROW(out.commit(), IoError) << ext;
    }
    EXPECT_FALSE(std::filesystem::exists(path)) << ext;
    EXPECT_FALSE(test::has_temporaries(dir)) << ext;
  }
  EXPECT_THROW(ImageBandWriter(dir + "/f.png", 4, 4, {"Y"}, PixelType::kFloat), IoError);
}

}  // namespace
}  // namespace lw
