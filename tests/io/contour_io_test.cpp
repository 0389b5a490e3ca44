#include "io/contour_io.h"

#include <gtest/gtest.h>

#include <fstream>

#include "io/io_error.h"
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
