#include "io/tiff_row_sink.h"

#include <gtest/gtest.h>
#include <tiffio.h>

#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "common/io_error.h"
#include "io/geotiff_tags.h"
#include "io/image_backend.h"
#include "tests/io/io_test_util.h"

namespace lw {
namespace {

size_t sample_bytes(PixelType t) { return is_integer(t) ? pixel_type_bits(t) / 8 : sizeof(float); }

// Random interleaved samples of `type` (floats of either sign, integers
// over the whole range), as bytes.
std::vector<unsigned char> random_samples(size_t n, PixelType type, std::mt19937& rng) {
  std::vector<unsigned char> out(n * sample_bytes(type));
  for (size_t i = 0; i < n; ++i) {
    const uint32_t r = rng();
    switch (type) {
      case PixelType::kUInt8: out[i] = static_cast<uint8_t>(r); break;
      case PixelType::kUInt16: reinterpret_cast<uint16_t*>(out.data())[i] = static_cast<uint16_t>(r); break;
      case PixelType::kInt16: reinterpret_cast<int16_t*>(out.data())[i] = static_cast<int16_t>(r); break;
      default: reinterpret_cast<float*>(out.data())[i] = (static_cast<float>(r % 20001) - 10000.f) / 37.f; break;
    }
  }
  return out;
}

// Over random sizes (strips cut anywhere, images shorter than a strip),
// grey and RGB, every sample type it takes, rows given in random bands:
// OpenImageIO reads back every sample, and the file is laid out as OIIO's
// writer lays it out (deflate, the predictor of the type, 32-row strips),
// with the GeoTIFF tags.
TEST(TiffRowSink, OpenImageIoReadsBackWhatWasWritten) {
  const std::string dir = test::temp_dir("tiff_row_sink");
  std::mt19937 rng(5);
  GeoReference geo;
  geo.valid = true;
  geo.transform = {500000, 10, 0, 4650000, 0, -10};
  geo.keys = {{1024, "GTModelTypeGeoKey", GeoKey::kShort, "1"}, {3072, "ProjectedCSTypeGeoKey", GeoKey::kShort, "32633"}};
  const PixelType types[] = {PixelType::kUInt8, PixelType::kUInt16, PixelType::kInt16, PixelType::kFloat};
  for (int trial = 0; trial < 24; ++trial) {
    ImageFileWrite w;
    w.width = 1 + static_cast<int>(rng() % 150);
    w.height = 1 + static_cast<int>(rng() % 100);
    w.channel_names = trial % 2 ? std::vector<std::string>{"R", "G", "B"} : std::vector<std::string>{"Y"};
    w.type = types[trial % 4];
    w.geo = trial % 3 == 0 ? &geo : nullptr;
    ASSERT_TRUE(tiff_row_sink_takes(w));
    const int C = static_cast<int>(w.channel_names.size());
    const size_t row = static_cast<size_t>(w.width) * C * sample_bytes(w.type);
    const std::vector<unsigned char> pixels = random_samples(static_cast<size_t>(w.width) * w.height * C, w.type, rng);
    const std::string path = dir + "/out" + std::to_string(trial) + ".tif";
    const std::string what = path + " " + std::to_string(w.width) + "x" + std::to_string(w.height) + " " +
                             pixel_type_name(w.type);
    {
      const auto sink = create_tiff_row_sink(path, path, w);
      for (int y = 0; y < w.height;) {
        const int n = std::min(w.height - y, 1 + static_cast<int>(rng() % 45));
        sink->write_rows(y, y + n, pixels.data() + row * y);
        y += n;
      }
      sink->close();
    }
    const auto in = image_backend().open(path);
    ASSERT_EQ(in->info().width, w.width) << what;
    ASSERT_EQ(in->info().height, w.height) << what;
    ASSERT_EQ(in->info().channel_names, w.channel_names) << what;
    ASSERT_EQ(in->info().pixel_type, w.type) << what;
    std::vector<unsigned char> back(pixels.size());
    in->read_rows(0, w.height, w.type, back.data());
    EXPECT_TRUE(back == pixels) << what;

    TIFF* tif = TIFFOpen(path.c_str(), "r");
    ASSERT_NE(tif, nullptr) << what;
    uint16_t compression = 0, predictor = 0;
    uint32_t rows_per_strip = 0;
    TIFFGetField(tif, TIFFTAG_COMPRESSION, &compression);
    TIFFGetField(tif, TIFFTAG_PREDICTOR, &predictor);
    TIFFGetField(tif, TIFFTAG_ROWSPERSTRIP, &rows_per_strip);
    TIFFClose(tif);
    EXPECT_EQ(compression, COMPRESSION_ADOBE_DEFLATE) << what;
    EXPECT_EQ(predictor, is_integer(w.type) ? PREDICTOR_HORIZONTAL : PREDICTOR_FLOATINGPOINT) << what;
    EXPECT_EQ(rows_per_strip, 32u) << what;
    const GeoReference g = read_geotiff_tags(path);
    EXPECT_EQ(g.valid, w.geo != nullptr) << what;
    if (w.geo) EXPECT_EQ(g.transform, geo.transform) << what;
  }
}

// Alpha and extra channels, and half samples, stay with OpenImageIO; a file
// that cannot be created is an error naming it.
TEST(TiffRowSink, TakesGreyAndRgbOnlyAndNamesTheFileItCannotCreate) {
  ImageFileWrite w;
  w.width = w.height = 4;
  w.type = PixelType::kUInt8;
  for (const auto& names : std::vector<std::vector<std::string>>{{"Y", "A"}, {"R", "G", "B", "A"}, {"a", "b", "c", "d", "e"}}) {
    w.channel_names = names;
    EXPECT_FALSE(tiff_row_sink_takes(w)) << names.size();
  }
  w.channel_names = {"Y"};
  w.type = PixelType::kHalf;
  EXPECT_FALSE(tiff_row_sink_takes(w));
  w.type = PixelType::kUInt8;
  const std::string bad = test::temp_dir("tiff_row_sink_bad") + "/no/such/folder/x.tif";
  try {
    create_tiff_row_sink(bad, bad, w);
    FAIL() << "created " << bad;
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lw
