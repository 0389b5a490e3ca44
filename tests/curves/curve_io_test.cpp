#include "curves/curve_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/io_error.h"
#include "tests/test_util.h"

namespace lw {
namespace {

std::string write(const std::string& name, const std::string& text) {
  const std::string path = test::temp_dir("curves") + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string svg_path(const std::string& d) { return "<svg><path d=\"" + d + "\"/></svg>\n"; }

// The message of read_curve's refusal ("" when it reads the file).
std::string refusal(const std::string& path) {
  try {
    read_curve(path);
  } catch (const IoError& e) {
    return e.what();
  }
  return "";
}

TEST(CurveIo, ReadsPathsPolylinesAndText) {
  bool closed = true;
  // M, L, H, V and relative forms: every vertex, in order.
  const auto open = read_curve(write("open.svg", svg_path("M 0 0 L 10 0 h 5 V 4 l -1 1")), &closed);
  EXPECT_FALSE(closed);
  const std::vector<curves::Point> want = {{0, 0}, {10, 0}, {15, 0}, {15, 4}, {14, 5}};
  ASSERT_EQ(open.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(open[i].x, want[i].x);
    EXPECT_EQ(open[i].y, want[i].y);
  }
  const auto ring = read_curve(write("ring.svg", svg_path("M 0 0 L 4 0 L 4 4 L 0 4 Z")), &closed);
  EXPECT_TRUE(closed);
  EXPECT_EQ(ring.size(), 4u);  // the closing point dropped
  const auto text = read_curve(write("pts.txt", "# a curve\n0 0\n1 2\n2 0\n"), &closed);
  EXPECT_FALSE(closed);
  EXPECT_EQ(text.size(), 3u);
}

// Issue 11, defect 10: two subpaths are not joined into one curve.
TEST(CurveIo, SecondSubpathIsRefused) {
  for (const char* d : {"M 0 0 L 10 0 M 20 0 L 30 5", "M 0 0 L 10 0 m 5 5 l 1 1", "M 0 0 L 4 0 L 4 4 Z M 9 9 L 10 10",
                        "M 0 0 L 4 0 L 4 4 Z L 8 8"}) {
    const std::string m = refusal(write("two.svg", svg_path(d)));
    EXPECT_NE(m.find("second subpath"), std::string::npos) << d << ": " << m;
  }
  EXPECT_NE(refusal(write("after_z.svg", svg_path("M 0 0 L 4 0 L 4 4 Z 5 5"))).find("goes on after Z"),
            std::string::npos);
  EXPECT_NE(refusal(write("no_m.svg", svg_path("L 0 0 L 4 0"))).find("must start with M"), std::string::npos);
}

// Issue 11, defect 10: a text line is exactly "x y", naming file and line.
TEST(CurveIo, TextLinesAreExactlyTwoNumbers) {
  const std::string path = write("junk.txt", "0 0\n1 1\n2 0 junk\n");
  const std::string m = refusal(path);
  EXPECT_EQ(m, path + ": line 3: expected \"x y\" (two finite numbers), got 3 values");
  EXPECT_NE(refusal(write("z.txt", "z 1\n0 0\n1 1\n")).find("line 1:"), std::string::npos);
}

// Issue 11, defect 9: curves are written as .svg or .txt only, and nothing
// is left behind for any other extension.
TEST(CurveIo, UnknownOutputExtensionIsRefused) {
  const std::string pdf = test::temp_dir("curves") + "/o.pdf";
  const std::vector<curves::Point> control = {{0, 0}, {1, 1}, {2, 0}, {3, 1}};
  EXPECT_THROW(check_curve_output(pdf), IoError);
  EXPECT_THROW(write_curve(pdf, 3, 0, control), IoError);
  EXPECT_THROW(write_closed_curve(pdf, control), IoError);
  EXPECT_FALSE(std::filesystem::exists(pdf));
  EXPECT_NO_THROW(check_curve_output(test::temp_dir("curves") + "/o.SVG"));
}

}  // namespace
}  // namespace lw
