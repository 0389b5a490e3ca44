#include "io/image_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "common/io_error.h"
#include "tests/test_util.h"

namespace lw {
namespace {

std::string temp_dir() {
  static const std::string d = test::temp_dir("io");
  return d;
}

Image make(int w, int h, std::vector<std::string> ch, PixelType t) {
  Image img;
  img.width = w;
  img.height = h;
  img.channel_names = ch;
  img.pixel_type = t;
  img.planes.resize(static_cast<size_t>(w) * h * ch.size());
  const double top = is_integer(t) ? pixel_type_max(t) : 1.0;
  for (size_t i = 0; i < img.planes.size(); ++i)
    img.planes[i] = is_integer(t) ? static_cast<float>((i * 37) % static_cast<size_t>(top + 1)) : static_cast<float>(i) * 0.001f;
  return img;
}

TEST(ImageIo, RoundTripsKeepValuesAndTypes) {
  struct Case {
    const char* file;
    PixelType type;
    std::vector<std::string> ch;
  };
  const Case cases[] = {{"g8.png", PixelType::kUInt8, {"Y"}},
                        {"rgb8.png", PixelType::kUInt8, {"R", "G", "B"}},
                        {"rgba8.png", PixelType::kUInt8, {"R", "G", "B", "A"}},
                        {"rgba16.png", PixelType::kUInt16, {"R", "G", "B", "A"}},
                        {"rgba16.tif", PixelType::kUInt16, {"R", "G", "B", "A"}},
                        {"g16.png", PixelType::kUInt16, {"Y"}},
                        {"g8.pgm", PixelType::kUInt8, {"Y"}},
                        {"f.exr", PixelType::kFloat, {"R", "G", "B"}},
                        {"f.tif", PixelType::kFloat, {"Y"}}};
  for (const Case& c : cases) {
    const Image img = make(37, 23, c.ch, c.type);
    const std::string path = temp_dir() + "/" + c.file;
    write_image(path, img, c.type);
    const Image back = read_image(path);
    EXPECT_EQ(back.width, 37) << c.file;
    EXPECT_EQ(back.height, 23) << c.file;
    EXPECT_EQ(back.channels(), static_cast<int>(c.ch.size())) << c.file;
    EXPECT_EQ(back.pixel_type, c.type) << c.file;
    EXPECT_EQ(back.planes, img.planes) << c.file;
  }
}

TEST(ImageIo, ErrorsNameTheFile) {
  const std::string missing = temp_dir() + "/missing.png";
  try {
    read_image(missing);
    FAIL();
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(missing, 0), 0u) << e.what();
  }
  const std::string junk = temp_dir() + "/junk.png";
  std::ofstream(junk) << "this is not a PNG";
  EXPECT_THROW(read_image(junk), IoError);
  EXPECT_THROW(write_image(temp_dir() + "/float.png", make(4, 4, {"Y"}, PixelType::kFloat), PixelType::kFloat), IoError);
  // 16-bit PNM is refused (OpenImageIO 2.4 scrambles it), and nothing is written.
  for (const char* name : {"/g16.pgm", "/rgb16.ppm"}) {
    const std::string pnm = temp_dir() + name;
    try {
      write_image(pnm, make(4, 4, {"Y"}, PixelType::kUInt16), PixelType::kUInt16);
      FAIL() << pnm;
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("use .png or .tif"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(pnm));
  }
}

TEST(ImageIo, FailedWriteLeavesNothing) {
  const std::string dir = temp_dir() + "/no_such_dir/x.png";
  EXPECT_THROW(write_image(dir, make(4, 4, {"Y"}, PixelType::kUInt8), PixelType::kUInt8), IoError);
  int left = 0;
  for (auto& e : std::filesystem::directory_iterator(temp_dir()))
    if (e.path().string().find(".tmp-") != std::string::npos) ++left;
  EXPECT_EQ(left, 0);
}

TEST(ImageIo, IntegerWritesRoundAndClamp) {
  Image img = make(3, 1, {"Y"}, PixelType::kFloat);
  img.planes = {-3.2f, 127.6f, 300.f};
  const std::string path = temp_dir() + "/clamp.png";
  write_image(path, img, PixelType::kUInt8);
  EXPECT_EQ(read_image(path).planes, (std::vector<float>{0.f, 128.f, 255.f}));
}

}  // namespace
}  // namespace lw
