// `lenswave tile` and `lenswave curve` as a user runs them: the parsing
// defects of issue 11 (6, 9, 10).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/test_util.h"

namespace lw {
namespace {

std::string dir() {
  static const std::string d = test::temp_dir("cli_tile");
  return d;
}

std::pair<int, std::string> run(const std::string& args) { return test::run_command(std::string(LENSWAVE_BIN) + " " + args); }

void expect_one_line_error(const std::pair<int, std::string>& r, const std::string& must_contain) {
  EXPECT_NE(r.first, 0) << r.second;
  EXPECT_EQ(std::count(r.second.begin(), r.second.end(), '\n'), 1) << r.second;
  EXPECT_EQ(r.second.rfind("lenswave: ", 0), 0u) << r.second;
  EXPECT_NE(r.second.find(must_contain), std::string::npos) << r.second;
}

// The z of every "v x y z" line of an OBJ file, in order.
std::vector<double> obj_z(const std::string& path) {
  std::ifstream in(path);
  std::vector<double> z;
  for (std::string line; std::getline(in, line);) {
    std::istringstream s(line);
    std::string tag;
    double x, y, w;
    if (s >> tag >> x >> y >> w && tag == "v") z.push_back(w);
  }
  return z;
}

// Defect 6: two plain files (no z line) are slices 0 and 1, in file order.
TEST(CliTile, PlainFilesStackInOrder) {
  std::ofstream(dir() + "/A.txt") << "0 0\n4 0\n4 4\n0 4\n";
  std::ofstream(dir() + "/B.txt") << "1 1\n3 1\n3 3\n1 3\n";
  const auto r = run("tile " + dir() + "/A.txt " + dir() + "/B.txt -o " + dir() + "/m.obj --method fku");
  ASSERT_EQ(r.first, 0) << r.second;
  const std::vector<double> z = obj_z(dir() + "/m.obj");
  ASSERT_EQ(z.size(), 8u);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(z[i], i < 4 ? 0 : 1) << i;
  // A third plain file after a two-contour one: index 2 of the stack.
  std::ofstream(dir() + "/AB.txt") << "0 0\n4 0\n4 4\n0 4\n\n1 1\n3 1\n3 3\n1 3\n";
  const auto r3 = run("tile " + dir() + "/AB.txt " + dir() + "/A.txt -o " + dir() + "/m3.obj --method fku");
  ASSERT_EQ(r3.first, 0) << r3.second;
  const std::vector<double> z3 = obj_z(dir() + "/m3.obj");
  ASSERT_EQ(z3.size(), 12u);
  EXPECT_EQ(z3.back(), 2);
}

// Defect 10: "0 0 junk" is refused naming file and line; no mesh is written.
// Defect 9: an output extension that is no mesh format is refused up front.
TEST(CliTile, ExtraTokensAreOneLineErrors) {
  std::ofstream(dir() + "/A.txt") << "0 0\n4 0\n4 4\n0 4\n";
  std::ofstream(dir() + "/junk.txt") << "0 0 junk\n4 0\n4 4\n";
  const std::string out = dir() + "/junk.obj";
  expect_one_line_error(run("tile " + dir() + "/A.txt " + dir() + "/junk.txt -o " + out), "junk.txt: line 1: expected");
  EXPECT_FALSE(std::filesystem::exists(out));
  // An unknown mesh extension is refused before the tiling runs.
  expect_one_line_error(run("tile " + dir() + "/A.txt " + dir() + "/A.txt -o " + dir() + "/m.xyz"),
                        "m.xyz: mesh format by extension");
}

// Defects 9 and 10 for curves: an output extension that is neither .svg nor
// .txt, and two subpaths, are one-line errors that write nothing.
TEST(CliCurve, RefusesUnknownOutputAndSecondSubpath) {
  std::ofstream(dir() + "/c.svg") << "<svg><path d=\"M 0 0 C 10 20 30 20 40 0 L 50 5 L 60 0 L 70 5\"/></svg>\n";
  for (const char* sub : {"smooth", "fit", "edit --move 1:0,1"}) {
    const std::string out = dir() + "/o.pdf";
    expect_one_line_error(run(std::string("curve ") + sub + " " + dir() + "/c.svg -o " + out), "o.pdf: curve format by extension");
    EXPECT_FALSE(std::filesystem::exists(out));
  }
  ASSERT_EQ(run("curve smooth " + dir() + "/c.svg -o " + dir() + "/o.svg").first, 0);
  std::ofstream(dir() + "/two.svg") << "<svg><path d=\"M 0 0 L 10 0 L 20 5 M 30 0 L 40 5 L 50 0\"/></svg>\n";
  expect_one_line_error(run("curve smooth " + dir() + "/two.svg -o " + dir() + "/t.svg"), "second subpath");
  EXPECT_FALSE(std::filesystem::exists(dir() + "/t.svg"));
}

}  // namespace
}  // namespace lw
