#include "tiling/contour_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/io_error.h"
#include "tests/test_util.h"
#include "tiling/optimal_tiling.h"

namespace lw {
namespace {

std::string write(const std::string& name, const std::string& text) {
  const std::string path = test::temp_dir("contours") + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(ContourIo, ReadsStacksAndBareFiles) {
  const auto stack = read_contours(write("stack.txt", "# two slices\nz 1.5\n0 0\n1 0\n1 1\n\nz 4\n0 0\n2 0\n2 2\n0 2\n"));
  ASSERT_EQ(stack.size(), 2u);
  EXPECT_EQ(stack[0].z, 1.5);
  EXPECT_EQ(stack[1].points.size(), 4u);
  const auto bare = read_contours(write("bare.txt", "0 0\n1 0\n0 1\n"));
  ASSERT_EQ(bare.size(), 1u);
  EXPECT_EQ(bare[0].z, 0);
}

TEST(ContourIo, BadInputIsOneClearError) {
  const auto fails = [](const std::string& path, const std::string& what) {
    try {
      read_contours(path);
      ADD_FAILURE() << path;
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  fails(write("two.txt", "0 0\n1 1\n"), "at least 3");
  fails(write("nan.txt", "0 0\nnan 1\n1 0\n"), "finite");
  fails(write("bowtie.txt", "0 0\n1 1\n1 0\n0 1\n"), "intersects itself");
  fails(write("empty.txt", ""), "no contour");
  fails(test::temp_dir("contours") + "/missing.txt", "cannot open");
}

// Issue 11, defect 6: a contour without z sits at its index in the whole
// stack, which the caller passes as first_index; a given z is kept.
TEST(ContourIo, DefaultZIsTheIndexInTheStack) {
  const auto two = read_contours(write("plain2.txt", "0 0\n1 0\n0 1\n\n0 0\n2 0\n0 2\n"), 3);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0].z, 3);
  EXPECT_EQ(two[1].z, 4);
  const auto given = read_contours(write("given.txt", "z 7.5\n0 0\n1 0\n0 1\n"), 3);
  EXPECT_EQ(given[0].z, 7.5);
  const auto json = read_contours(write("plain.json", "[[[0,0],[1,0],[0,1]], {\"z\": 9, \"points\": [[0,0],[1,0],[0,1]]}]"), 5);
  ASSERT_EQ(json.size(), 2u);
  EXPECT_EQ(json[0].z, 5);
  EXPECT_EQ(json[1].z, 9);
}

// Issue 11, defect 10: a point line is exactly two numbers; anything after
// them is refused naming the file and the line, not ignored.
TEST(ContourIo, ExtraTokensAreRefusedNamingTheLine) {
  const auto fails = [](const std::string& path, const std::string& what) {
    try {
      read_contours(path);
      ADD_FAILURE() << path;
    } catch (const IoError& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind(path + ": ", 0), 0u) << m;
      EXPECT_NE(m.find(what), std::string::npos) << m;
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
  };
  fails(write("junk.txt", "0 0\n1 0 junk\n0 1\n"), "line 2: expected \"x y\" (two finite numbers), got 3 values");
  fails(write("three.txt", "0 0 0\n1 0\n0 1\n"), "line 1: expected \"x y\"");
  fails(write("glued.txt", "0 0\n1 0junk\n0 1\n"), "line 2: expected \"x y\" (finite numbers)");
  fails(write("one.txt", "0 0\n1\n0 1\n"), "line 2: expected \"x y\" (two finite numbers), got 1 value");
  fails(write("zjunk.txt", "z 1 2\n0 0\n1 0\n0 1\n"), "line 1: expected \"z VALUE\"");
  fails(write("inf.txt", "0 0\n1 inf\n0 1\n"), "line 2: expected \"x y\" (finite numbers)");
  // Comments and Windows line ends stay fine.
  EXPECT_EQ(read_contours(write("crlf.txt", "0 0  # corner\r\n1 0\r\n0 1\r\n"))[0].points.size(), 3u);
}

// Issue 11, defect 9: contours are written as .txt or .json only.
TEST(ContourIo, UnknownOutputExtensionIsRefused) {
  const std::string pdf = test::temp_dir("contours") + "/c.pdf";
  const std::vector<tiling::Contour> one = read_contours(write("out.txt", "0 0\n1 0\n0 1\n"));
  EXPECT_THROW(check_contours_output(pdf), IoError);
  EXPECT_THROW(write_contours(pdf, one), IoError);
  EXPECT_FALSE(std::filesystem::exists(pdf));
  EXPECT_NO_THROW(check_contours_output(test::temp_dir("contours") + "/c.JSON"));
}

// JSON in both shapes, and write_contours round-trips text and JSON.
TEST(ContourIo, JsonAndRoundTrips) {
  const auto obj = read_contours(write("c.json", R"({"contours": [{"z": 2, "points": [[0,0],[1,0],[1,1]]},
                                                                   {"points": [[0,0],[2,0],[2,2],[0,2]]}]})"));
  ASSERT_EQ(obj.size(), 2u);
  EXPECT_EQ(obj[0].z, 2);
  EXPECT_EQ(obj[1].z, 1);  // default: its index
  const auto bare = read_contours(write("bare.json", "[[[0,0],[1,0],[0,1]]]"));
  ASSERT_EQ(bare.size(), 1u);
  EXPECT_EQ(bare[0].points.size(), 3u);
  for (const char* name : {"round.txt", "round.json"}) {
    const std::string path = test::temp_dir("contours") + "/" + name;
    write_contours(path, obj);
    const auto back = read_contours(path);
    ASSERT_EQ(back.size(), obj.size());
    for (size_t i = 0; i < obj.size(); ++i) {
      EXPECT_EQ(back[i].z, obj[i].z);
      ASSERT_EQ(back[i].points.size(), obj[i].points.size());
      for (size_t k = 0; k < obj[i].points.size(); ++k) EXPECT_EQ(back[i].points[k].x, obj[i].points[k].x);
    }
  }
}

TEST(ContourIo, BadJsonIsOneClearError) {
  const auto fails = [](const std::string& text, const std::string& what) {
    try {
      read_contours(write("bad.json", text));
      ADD_FAILURE() << text;
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  fails("{", "not valid JSON");
  fails("[]", "no contour");
  fails(R"({"contours": [{"z": 0}]})", "no \"points\"");
  fails(R"([[[0,0],[1,0]]])", "at least 3");
  fails(R"([[[0,0],[1,"a"],[0,1]]])", "two numbers");
  fails(R"([[[0,0],[1,1],[1,0],[0,1]]])", "intersects itself");
}

// A cap closes a contour: n - 2 triangles, facing the way asked.
TEST(ContourIo, CapsCloseTheContour) {
  tiling::Contour c;
  c.points = {{0, 0}, {2, 0}, {2, 2}, {1, 1}, {0, 2}};  // counter-clockwise, one reflex vertex
  Mesh mesh;
  for (const auto& p : c.points) mesh.vertices.push_back({p.x, p.y, 0});
  append_cap(c, 0, true, &mesh);
  append_cap(c, 0, false, &mesh);
  ASSERT_EQ(mesh.triangles.size(), 6u);
  const auto normal_z = [&](const std::array<int, 3>& t) {
    const auto &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &d = mesh.vertices[t[2]];
    return (b[0] - a[0]) * (d[1] - a[1]) - (b[1] - a[1]) * (d[0] - a[0]);
  };
  for (int i = 0; i < 3; ++i) EXPECT_GT(normal_z(mesh.triangles[i]), 0);
  for (int i = 3; i < 6; ++i) EXPECT_LT(normal_z(mesh.triangles[i]), 0);
}

TEST(ContourIo, MeshesInThreeFormats) {
  tiling::Contour p, q;
  p.points = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  q = p;
  q.z = 1;
  Mesh mesh;
  append_band(p, q, tiling::optimal_tiling(p, q), &mesh);
  EXPECT_EQ(mesh.vertices.size(), 8u);
  EXPECT_EQ(mesh.triangles.size(), 8u);
  const std::string dir = test::temp_dir("contours");
  write_mesh(dir + "/m.obj", mesh);
  write_mesh(dir + "/m.ply", mesh);
  write_mesh(dir + "/m.stl", mesh);
  std::ifstream stl(dir + "/m.stl", std::ios::binary | std::ios::ate);
  EXPECT_EQ(static_cast<long>(stl.tellg()), 84 + 50 * 8);
  std::ifstream obj(dir + "/m.obj");
  int faces = 0;
  for (std::string line; std::getline(obj, line);) faces += line.rfind("f ", 0) == 0;
  EXPECT_EQ(faces, 8);
  EXPECT_THROW(write_mesh(dir + "/m.xyz", mesh), IoError);
}

}  // namespace
}  // namespace lw
