#include "io/background_band_writer.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <random>

#include "common/io_error.h"
#include "io/image_band_writer.h"
#include "tests/io/io_test_util.h"

namespace lw {
namespace {

std::string bytes_of(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// Rows [y0, y0 + rows) of `img`, into `band` (reused, as a reconstructor reuses its band).
void rows_of(const Image& img, int y0, int rows, Image* band) {
  band->width = img.width;
  band->height = rows;
  band->channel_names = img.channel_names;
  band->pixel_type = img.pixel_type;
  band->planes.clear();
  for (int c = 0; c < img.channels(); ++c)
    band->planes.insert(band->planes.end(), img.plane(c) + static_cast<size_t>(y0) * img.width,
                        img.plane(c) + static_cast<size_t>(y0 + rows) * img.width);
}

// Bands of random heights from one reused buffer, overwritten as soon as
// write() returns: byte for byte the file ImageBandWriter writes, for every
// format the bands go to.
TEST(BackgroundBandWriter, WritesTheFileImageBandWriterWrites) {
  const std::string dir = test::temp_dir("background_band_writer");
  std::mt19937 rng(5);
  const struct {
    const char* ext;
    PixelType type;
  } cases[] = {{"tif", PixelType::kUInt8}, {"tif", PixelType::kUInt16}, {"tif", PixelType::kFloat},
               {"exr", PixelType::kUInt8}, {"exr", PixelType::kFloat},  {"png", PixelType::kUInt16}};
  for (const auto& k : cases) {
    for (int channels : {1, 3}) {
      const std::string what = std::string(k.ext) + " " + pixel_type_name(k.type) + " x" + std::to_string(channels);
      const int w = 1 + static_cast<int>(rng() % 200), h = 1 + static_cast<int>(rng() % 150);
      const std::vector<std::string> names = channels == 1 ? std::vector<std::string>{"Y"} : std::vector<std::string>{"R", "G", "B"};
      Image img = test::noise_image(w, h, names, is_integer(k.type) ? k.type : PixelType::kFloat, rng());
      const std::string plain = dir + "/plain." + k.ext, background = dir + "/background." + k.ext;
      ImageBandWriter a(plain, w, h, names, k.type);
      BackgroundBandWriter b(background, w, h, names, k.type);
      Image band;
      for (int y0 = 0; y0 < h;) {
        const int rows = std::min(h - y0, 1 + static_cast<int>(rng() % 40));
        rows_of(img, y0, rows, &band);
        a.write(band);
        b.write(band);
        std::fill(band.planes.begin(), band.planes.end(), 77.0f);  // the caller's next band
        y0 += rows;
      }
      a.commit();
      b.commit();
      EXPECT_EQ(bytes_of(plain), bytes_of(background)) << what;
      EXPECT_FALSE(test::has_temporaries(dir)) << what;
    }
  }
}

// A band that does not fit fails its write on the writer's thread: the
// error comes out of the next write() or commit(), and nothing is left
// behind; nor is anything when the writer is given up before commit().
TEST(BackgroundBandWriter, ErrorsComeOutAndNothingIsLeft) {
  const std::string dir = test::temp_dir("background_band_writer_errors");
  const Image img = test::noise_image(16, 16, {"Y"}, PixelType::kUInt8, 1);
  Image band, wide;
  rows_of(img, 0, 8, &band);
  rows_of(test::noise_image(17, 16, {"Y"}, PixelType::kUInt8, 2), 0, 8, &wide);
  for (const char* ext : {"tif", "exr"}) {
    const std::string path = dir + "/out." + ext;
    {
      BackgroundBandWriter out(path, 16, 16, {"Y"}, PixelType::kUInt8);
      out.write(wide);
      EXPECT_THROW(out.write(band), IoError) << ext;
    }
    {
      BackgroundBandWriter out(path, 16, 16, {"Y"}, PixelType::kUInt8);
      out.write(band);
      out.write(wide);
      EXPECT_THROW(out.commit(), IoError) << ext;
    }
    {
      BackgroundBandWriter out(path, 16, 16, {"Y"}, PixelType::kUInt8);
      out.write(band);
      EXPECT_THROW(out.commit(), IoError) << ext;  // rows missing
    }
    {
      BackgroundBandWriter out(path, 16, 16, {"Y"}, PixelType::kUInt8);
      out.write(band);  // given up while the write may still run
    }
    EXPECT_FALSE(std::filesystem::exists(path)) << ext;
    EXPECT_FALSE(test::has_temporaries(dir)) << ext;
  }
}

}  // namespace
}  // namespace lw
