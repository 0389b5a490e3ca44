#include "pipeline/transform_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "common/io_error.h"
#include "store/store.h"
#include "tests/test_util.h"

namespace lw {
namespace {

std::string temp_path(const std::string& name) {
  return test::temp_dir("tf") + "/" + name;
}

TransformData sample() {
  TransformData t;
  TransformHeader& h = t.header;
  h.filter = "bior2.2";
  h.levels = 3;
  h.original_width = 70;
  h.original_height = 45;
  h.padded_width = 72;
  h.padded_height = 48;
  h.pixel_type = PixelType::kUInt16;
  h.channels = {"R", "G", "B"};
  t.planes.resize(72 * 48 * 3);
  for (size_t i = 0; i < t.planes.size(); ++i) t.planes[i] = static_cast<float>(i) * 0.5f - 100.f;
  return t;
}

TEST(TransformFile, RoundTripKeepsHeaderDataAndChannelOrder) {
  const std::string path = temp_path("t.exr");
  const TransformData t = sample();
  write_transform(path, t);
  const TransformData back = read_transform(path);
  EXPECT_EQ(back.header.filter, "bior2.2");
  EXPECT_EQ(back.header.levels, 3);
  EXPECT_EQ(back.header.original_width, 70);
  EXPECT_EQ(back.header.padded_height, 48);
  EXPECT_EQ(back.header.pixel_type, PixelType::kUInt16);
  EXPECT_EQ(back.header.layout, Layout::kBalanced);
  EXPECT_EQ(back.header.channels, (std::vector<std::string>{"R", "G", "B"}));
  EXPECT_EQ(back.planes, t.planes);
}

// Refusals of damaged, foreign, newer and truncated files are open_store's
// (read_transform(path) opens through it): Store.RejectsBadFiles checks each
// message. Here only that the path form passes them on.
TEST(TransformFile, RefusalsComeFromTheStore) {
  EXPECT_THROW(read_transform(temp_path("absent.exr")), IoError);
}

}  // namespace
}  // namespace lw
