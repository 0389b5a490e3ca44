// Runs the real `lenswave` command as a user would and checks files, exit
// codes and messages.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "curves/curve_io.h"
#include "io/image_io.h"
#include "wavelet/filter_set.h"
#include "tests/test_util.h"

namespace lw {
namespace {

struct CommandResult {
  int code;
  std::string out;  // stdout and stderr together
};

CommandResult run(const std::string& args) {
  const auto [code, out] = test::run_command(std::string(LENSWAVE_BIN) + " " + args);
  return {code, out};
}

std::string dir() {
  static const std::string d = test::temp_dir("cli");
  return d;
}

std::string make_png(const std::string& name, int w, int h, unsigned seed = 0) {
  Image img;
  img.width = w;
  img.height = h;
  img.channel_names = {"R", "G", "B"};
  img.pixel_type = PixelType::kUInt8;
  img.planes.resize(static_cast<size_t>(w) * h * 3);
  for (size_t i = 0; i < img.planes.size(); ++i) img.planes[i] = static_cast<float>((i * 7919 + seed * 31337) % 256);
  const std::string path = dir() + "/" + name;
  write_image(path, img, PixelType::kUInt8);
  return path;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

TEST(Cli, BuildAndReconstructGiveBackEveryPixel) {
  const std::string in = make_png("photo.png", 203, 117);
  const std::string tr = dir() + "/photo.exr", back = dir() + "/back.png";
  CommandResult r = run("build " + in + " -o " + tr + " --filter cubic-inverse-powers --levels 4");
  ASSERT_EQ(r.code, 0) << r.out;
  r = run("reconstruct " + tr + " -o " + back);
  ASSERT_EQ(r.code, 0) << r.out;
  const Image a = read_image(in), b = read_image(back);
  EXPECT_EQ(b.pixel_type, PixelType::kUInt8);
  EXPECT_EQ(a.planes, b.planes);
  // Level 2 as float32 EXR: ceil(203/4) x ceil(117/4).
  r = run("reconstruct " + tr + " --level 2 -o " + dir() + "/l2.exr");
  ASSERT_EQ(r.code, 0) << r.out;
  const Image l2 = read_image(dir() + "/l2.exr");
  EXPECT_EQ(l2.width, 51);
  EXPECT_EQ(l2.height, 30);
  EXPECT_EQ(l2.pixel_type, PixelType::kFloat);
}

TEST(Cli, RoiIsTheCropOfTheLevelImage) {
  const std::string in = make_png("roi.png", 512, 384);
  const std::string tr = dir() + "/roi.exr";
  ASSERT_EQ(run("build " + in + " -o " + tr + " --levels 4").code, 0);
  CommandResult r = run("roi " + tr + " --context-level 3 --at 5,7 --levels 2 -o " + dir() + "/w.exr");
  ASSERT_EQ(r.code, 0) << r.out;
  ASSERT_EQ(run("reconstruct " + tr + " --level 1 -o " + dir() + "/l1.exr").code, 0);
  const Image w = read_image(dir() + "/w.exr"), l1 = read_image(dir() + "/l1.exr");
  ASSERT_EQ(w.width, 128);
  ASSERT_EQ(w.height, 128);
  for (int c = 0; c < 3; ++c)
    for (int y = 0; y < 128; ++y)
      for (int x = 0; x < 128; ++x)
        ASSERT_EQ(w.plane(c)[y * 128 + x], l1.plane(c)[(y + 28) * l1.width + x + 20]);
}

void expect_one_line_error(const CommandResult& r, const std::string& must_contain) {
  EXPECT_NE(r.code, 0) << r.out;
  EXPECT_EQ(lines(r.out), 1) << r.out;
  EXPECT_EQ(r.out.rfind("lenswave: ", 0), 0u) << r.out;
  EXPECT_NE(r.out.find(must_contain), std::string::npos) << r.out;
}

TEST(Cli, ErrorsAreOneLineAndLeaveNoOutput) {
  const std::string in = make_png("err.png", 64, 64);
  const std::string out = dir() + "/err.exr";
  expect_one_line_error(run("build " + dir() + "/nothing.png -o " + out), "nothing.png");
  expect_one_line_error(run("build " + in + " -o " + out + " --filter nope"), "unknown filter set 'nope'");
  expect_one_line_error(run("build " + in + " -o " + out + " --levels 9"), "at most");
  EXPECT_FALSE(std::filesystem::exists(out));
  // An EXR that is not a transform.
  Image plain = read_image(in);
  write_image(dir() + "/plain.exr", plain, PixelType::kFloat);
  expect_one_line_error(run("reconstruct " + dir() + "/plain.exr -o " + dir() + "/x.png"), "not a Lenswave store");
  // ...which contours reads as the image it is.
  const CommandResult c = run("contours " + dir() + "/plain.exr --iso 100 -o " + dir() + "/plain.txt");
  EXPECT_EQ(c.code, 0) << c.out;
  ASSERT_EQ(run("build " + in + " -o " + out + " --levels 2").code, 0);
  expect_one_line_error(run("roi " + out + " --context-level 2 --at 0,0 --levels 3 -o " + dir() + "/r.exr"),
                        "levels up");
  expect_one_line_error(run("roi " + out + " --context-level 2 --at 1,0 --levels 1 -o " + dir() + "/r.exr"),
                        "not inside");
  expect_one_line_error(run("reconstruct " + out + " --level 1 -o " + dir() + "/f.png"), ".exr or .tif");
  for (auto& e : std::filesystem::directory_iterator(dir()))
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
}

TEST(Cli, FiltersAndBench) {
  CommandResult r = run("filters");
  ASSERT_EQ(r.code, 0);
  // Every filter set of the library (FilterSet.EveryIssueNameIsListed holds the list itself).
  for (const FilterSet& f : filter_sets()) EXPECT_NE(r.out.find(f.name), std::string::npos) << f.name;
  r = run("bench transform --width 256 --height 256 --levels 4 --threads 1 --roi-windows 10");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* key : {"\"decompose_mpix_s\"", "\"reconstruct_mpix_s\"", "\"roi_us\""})
    EXPECT_NE(r.out.find(key), std::string::npos) << r.out;
}

// Issue 3: stacks, store commands and bad input, end to end.
TEST(Cli, StackBuildInfoVerifyAndSlices) {
  const std::string stack = dir() + "/stack";
  std::filesystem::create_directories(stack);
  for (int z = 0; z < 4; ++z) make_png("stack/frame" + std::to_string(z + 1) + ".png", 96, 64, z + 1);
  const std::string store = dir() + "/stack.exr";
  CommandResult r = run("build " + stack + " -o " + store + " --levels 3 --quiet --stats --spacing 1,1,2.5");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("MPix/s"), std::string::npos) << r.out;
  r = run("info " + store + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* field : {"\"slices\": 4", "\"levels\": 3", "\"pixel_type\": \"uint8\"", "\"spacing\": [1, 1, 2.5]"})
    EXPECT_NE(r.out.find(field), std::string::npos) << field << " in " << r.out;
  r = run("verify " + stack + " " + store);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("slice 3: max abs error 0"), std::string::npos) << r.out;
  // Against other images: a mismatch and a non-zero exit.
  std::filesystem::create_directories(dir() + "/other");
  for (int z = 0; z < 4; ++z) make_png("other/frame" + std::to_string(z + 1) + ".png", 96, 64, z + 7);
  r = run("verify " + dir() + "/other " + store);
  EXPECT_NE(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("MISMATCH"), std::string::npos) << r.out;
  ASSERT_EQ(run("reconstruct " + store + " --slice 2 -o " + dir() + "/f3.png").code, 0);
  EXPECT_EQ(read_image(dir() + "/f3.png").planes, read_image(stack + "/frame3.png").planes);
  ASSERT_EQ(run("roi " + store + " --slice 3 --context-level 3 --at 4,0 --size 8 --levels 3 -o " + dir() + "/w.png").code, 0);
  const Image w = read_image(dir() + "/w.png"), f4 = read_image(stack + "/frame4.png");
  ASSERT_EQ(w.width, 64);
  for (int c = 0; c < 3; ++c)  // level 0 columns 32..95 of slice 3, exactly
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x) ASSERT_EQ(w.plane(c)[y * 64 + x], f4.plane(c)[y * 96 + x + 32]);
  expect_one_line_error(run("reconstruct " + store + " --slice 9 -o " + dir() + "/x.png"), "no slice 9");
  // Ranges and merge.
  ASSERT_EQ(run("build " + stack + " -o " + dir() + "/r1.exr --levels 3 --slices 0-1 -q").code, 0);
  ASSERT_EQ(run("build " + stack + " -o " + dir() + "/r2.exr --levels 3 --slices 2-3 -q").code, 0);
  ASSERT_EQ(run("merge " + dir() + "/r2.exr " + dir() + "/r1.exr -o " + dir() + "/m.exr").code, 0);
  EXPECT_EQ(run("verify " + stack + " " + dir() + "/m.exr").code, 0);
}

// merge on the compact .lws (coded tiles copied: the merged store verifies
// bit for bit), and its refusals: ranges built with other settings, and
// ranges of another transform or codec, each a one-line error and no output.
TEST(Cli, MergeCompactRangesAndRefuseMismatches) {
  const std::string stack = dir() + "/mstack";
  std::filesystem::create_directories(stack);
  for (int z = 0; z < 4; ++z) make_png("mstack/frame" + std::to_string(z + 1) + ".png", 96, 64, z + 3);
  const auto range = [&](const std::string& name, const std::string& slices, const std::string& extra) {
    const std::string out = dir() + "/" + name;
    const CommandResult r = run("build " + stack + " -o " + out + " --levels 3 --slices " + slices + " -q " + extra);
    EXPECT_EQ(r.code, 0) << r.out;
    return out;
  };
  const std::string a = range("ma.lws", "0-1", ""), b = range("mb.lws", "2-3", "");
  const std::string merged = dir() + "/merged.lws";
  CommandResult r = run("merge " + b + " " + a + " -o " + merged);
  ASSERT_EQ(r.code, 0) << r.out;
  r = run("verify " + stack + " " + merged);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("slice 3: max abs error 0"), std::string::npos) << r.out;
  r = run("info " + merged + " --json");
  EXPECT_NE(r.out.find("\"slices\": 4"), std::string::npos) << r.out;
  const std::string out = dir() + "/refused.lws";
  // Another filter; another transform (float coefficients) or format (an
  // OpenEXR range), which the sample type and compression already tell
  // apart; another colour transform, the same in every other setting.
  expect_one_line_error(run("merge " + a + " " + range("mbq.lws", "2-3", "--filter haar") + " -o " + out),
                        "other settings");
  expect_one_line_error(run("merge " + a + " " + range("mbf.lws", "2-3", "--transform float") + " -o " + out),
                        "other settings");
  expect_one_line_error(run("merge " + a + " " + range("mbe.exr", "2-3", "") + " -o " + out), "other settings");
  expect_one_line_error(run("merge " + a + " " + range("mbc.lws", "2-3", "--color none") + " -o " + out),
                        "store with the integer transform, unlike");
  EXPECT_FALSE(std::filesystem::exists(out));
}

// Other tools open the store: OpenEXR's exrinfo and OpenImageIO's oiiotool.
TEST(Cli, StandardToolsReadTheStore) {
  const std::string stack = dir() + "/tools_stack";
  std::filesystem::create_directories(stack);
  for (int z = 0; z < 3; ++z) make_png("tools_stack/t" + std::to_string(z) + ".png", 40, 30, z);
  const std::string store = dir() + "/tools.exr";
  ASSERT_EQ(run("build " + stack + " -o " + store + " -q").code, 0);
  // Debian's exrinfo (OpenEXR 3.1.5) exits with random statuses on
  // multi-part files while printing the right thing: check what it prints.
  if (test::run_command("command -v exrinfo").first != 0) GTEST_SKIP() << "exrinfo is not installed";
  auto [rc1, info] = test::run_command("exrinfo " + store);
  (void)rc1;
  EXPECT_NE(info.find("slice_00002"), std::string::npos) << info;
  auto [rc2, oiio] = test::run_command("oiiotool --info " + store);
  EXPECT_EQ(rc2, 0) << oiio;
  EXPECT_NE(oiio.find("3 subimages"), std::string::npos) << oiio;
}

TEST(Cli, TileContours) {
  std::ofstream(dir() + "/a.txt") << "z 0\n0 0\n4 0\n4 4\n0 4\n";
  std::ofstream(dir() + "/b.txt") << "z 2\n1 1\n3 1\n3 3\n2 3.5\n1 3\n";
  for (const char* m : {"filterbank", "wavelet", "fku", "greedy-cs", "greedy-gd"}) {
    CommandResult r = run(std::string("tile ") + dir() + "/a.txt " + dir() + "/b.txt -o " + dir() + "/band.ply --stats --method " + m);
    ASSERT_EQ(r.code, 0) << r.out;
    for (const char* key : {"\"cost\"", "\"seconds\"", "\"vertices\"", "\"triangles\"", "\"edges_examined\""})
      EXPECT_NE(r.out.find(key), std::string::npos) << r.out;
  }
  std::ofstream(dir() + "/one.txt") << "0 0\n1 0\n0 1\n";
  expect_one_line_error(run("tile " + dir() + "/one.txt -o " + dir() + "/x.obj"), "at least two contours");
  std::ofstream(dir() + "/bow.txt") << "0 0\n1 1\n1 0\n0 1\n";
  expect_one_line_error(run("tile " + dir() + "/a.txt " + dir() + "/bow.txt -o " + dir() + "/x.obj"), "intersects itself");
}

// contours of a store goes band by band through the row-streaming tracer;
// a lossless store's level 0 is its image, so the contours are the ones the
// whole image gives, byte for byte (random smooth fields, several sizes).
TEST(Cli, ContoursOfALosslessStoreAreThoseOfItsImage) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 3; ++trial) {
    Image img;
    img.width = 60 + static_cast<int>(rng() % 200);
    img.height = 60 + static_cast<int>(rng() % 200);
    img.channel_names = {"R", "G", "B"};
    img.pixel_type = PixelType::kUInt8;
    img.planes.resize(static_cast<size_t>(img.width) * img.height * 3);
    const double fx = 0.02 + 0.01 * (rng() % 5), fy = 0.03 + 0.01 * (rng() % 5);
    for (int c = 0; c < 3; ++c)
      for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
          img.plane(c)[static_cast<size_t>(y) * img.width + x] =
              static_cast<float>(std::lrint(127.5 + 120 * std::sin(x * fx + c) * std::cos(y * fy) + (rng() % 9) - 4.0));
    const std::string in = dir() + "/field" + std::to_string(trial) + ".png";
    write_image(in, img, PixelType::kUInt8);
    const std::string store = dir() + "/field" + std::to_string(trial) + ".lws";
    ASSERT_EQ(run("build " + in + " -o " + store + " --tile-size 16 -q").code, 0);
    const std::string channel = std::to_string(trial);
    ASSERT_EQ(run("contours " + in + " --channel " + channel + " --iso 140 -o " + dir() + "/from_image.json").code, 0);
    const CommandResult c = run("contours " + store + " --channel " + channel + " --iso 140 -o " + dir() + "/from_store.json");
    ASSERT_EQ(c.code, 0) << c.out;
    EXPECT_EQ(slurp(dir() + "/from_image.json"), slurp(dir() + "/from_store.json")) << "trial " << trial;
  }
  expect_one_line_error(run("contours " + dir() + "/field0.lws --channel 3 --iso 140 -o " + dir() + "/x.json"), "no channel 3");
  expect_one_line_error(run("contours " + dir() + "/field0.lws --level 9 --iso 140 -o " + dir() + "/x.json"), "outside 0..");
}

// Masks of a growing and shrinking disc -> contours (from the slices and
// from their store) -> one capped surface: closed, every edge in exactly two
// triangles, once in each direction (consistently oriented), genus 0.
TEST(Cli, SegmentedVolumeToClosedSurface) {
  const std::string stack = dir() + "/mask_stack";
  std::filesystem::create_directories(stack);
  for (int z = 0; z < 6; ++z) {
    Image img;
    img.width = img.height = 48;
    img.channel_names = {"Y"};
    img.pixel_type = PixelType::kUInt8;
    img.planes.resize(48 * 48);
    const double r = 8 + 6 * std::sin(z * 0.6);
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 48; ++x) img.planes[y * 48 + x] = std::hypot(x - 24, (y - 22) * 1.3) <= r ? 255.0f : 0.0f;
    write_image(stack + "/m" + std::to_string(z) + ".png", img, PixelType::kUInt8);
  }
  ASSERT_EQ(run("build " + stack + " -o " + dir() + "/mask.exr -q").code, 0);
  for (const std::string& input : {stack, dir() + "/mask.exr"}) {
    const std::string contours = dir() + "/mask_contours.json";
    CommandResult c = run("contours " + input + " --iso 128 -o " + contours);
    ASSERT_EQ(c.code, 0) << c.out;
    for (const char* method : {"wavelet", "filterbank", "fku"}) {
      const std::string mesh = dir() + "/mask_surface.obj";
      CommandResult t = run("tile --stack " + contours + " --caps --base 8 -o " + mesh + " --method " + method);
      ASSERT_EQ(t.code, 0) << t.out;
      std::ifstream obj(mesh);
      long vertices = 0;
      std::map<std::pair<int, int>, int> directed;
      long faces = 0;
      for (std::string line; std::getline(obj, line);) {
        if (line.rfind("v ", 0) == 0) ++vertices;
        if (line.rfind("f ", 0) != 0) continue;
        std::istringstream s(line.substr(2));
        int v[3];
        s >> v[0] >> v[1] >> v[2];
        for (int k = 0; k < 3; ++k) directed[{v[k], v[(k + 1) % 3]}]++;
        ++faces;
      }
      ASSERT_GT(faces, 0);
      long undirected = 0;
      for (const auto& [e, count] : directed) {
        ASSERT_EQ(count, 1) << input << " " << method;
        ASSERT_EQ(directed.count({e.second, e.first}), 1u) << input << " " << method << ": open edge";
        undirected += e.first < e.second;
      }
      EXPECT_EQ(vertices - undirected + faces, 2) << input << " " << method;  // a sphere
    }
  }
  // Bad requests: an empty level, --threshold on a method without wavelets.
  expect_one_line_error(run("contours " + stack + " --iso 300 -o " + dir() + "/none.txt"), "crosses no slice");
  expect_one_line_error(run("tile --stack " + dir() + "/mask_contours.json --threshold 0.01 -o " + dir() + "/x.obj"),
                        "--method wavelet");
}

// compress: meets the L2 error it is asked for (measured by verify against
// the input), keeps the fraction it is asked for, and the store shrinks.
TEST(Cli, CompressMeetsItsTargets) {
  Image img;
  img.width = 160;
  img.height = 120;
  img.channel_names = {"R", "G", "B"};
  img.pixel_type = PixelType::kUInt8;
  img.planes.resize(160 * 120 * 3);
  for (int c = 0; c < 3; ++c)
    for (int y = 0; y < 120; ++y)
      for (int x = 0; x < 160; ++x)
        img.planes[(c * 120 + y) * 160 + x] =
            static_cast<float>(std::round(120 + 80 * std::sin(x * 0.07 + c) * std::cos(y * 0.05) + ((x * 31 + y * 17) % 7)));
  const std::string in = dir() + "/smooth.png", store = dir() + "/smooth.exr";
  write_image(in, img, PixelType::kUInt8);
  ASSERT_EQ(run("build " + in + " -o " + store + " -q").code, 0);
  double last_kept = 1;
  for (double pct : {0.5, 2.0, 5.0}) {
    const std::string lossy = dir() + "/smooth_lossy.exr";
    CommandResult r = run("compress " + store + " --l2-error " + std::to_string(pct) + " -o " + lossy);
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_LT(std::filesystem::file_size(lossy), std::filesystem::file_size(store)) << r.out;
    CommandResult v = run("verify " + in + " " + lossy);
    ASSERT_EQ(v.code, 0) << v.out;
    const size_t at = v.out.find("relative L2 error ");
    ASSERT_NE(at, std::string::npos) << v.out;
    const double err = std::stod(v.out.substr(at + 18));
    EXPECT_LE(err, pct * 1.05) << v.out;  // 8-bit rounding of the output adds a little
    const double kept = std::stod(r.out.substr(r.out.find("\"kept_fraction\": ") + 17));
    EXPECT_LE(kept, last_kept) << r.out;  // a looser bound never keeps more
    last_kept = kept;
  }
  CommandResult k = run("compress " + store + " --keep 0.1 -o " + dir() + "/smooth_keep.exr");
  ASSERT_EQ(k.code, 0) << k.out;
  const size_t at = k.out.find("\"kept_fraction\": ");
  ASSERT_NE(at, std::string::npos) << k.out;
  EXPECT_NEAR(std::stod(k.out.substr(at + 17)), 0.1, 0.01) << k.out;
  expect_one_line_error(run("compress " + store + " -o " + dir() + "/x.exr"), "--l2-error");
  expect_one_line_error(run("compress " + store + " --keep 3 -o " + dir() + "/x.exr"), "--keep");
  EXPECT_FALSE(std::filesystem::exists(dir() + "/x.exr"));
}

// Largest distance from a point of `points` to the polyline `curve`.
double distance_from(const std::vector<curves::Point>& points, const std::vector<curves::Point>& curve) {
  double worst = 0;
  for (const curves::Point& q : points) {
    double best = 1e300;
    for (size_t i = 0; i + 1 < curve.size(); ++i) {
      const curves::Point &a = curve[i], &b = curve[i + 1];
      const double ex = b.x - a.x, ey = b.y - a.y, len2 = ex * ex + ey * ey;
      const double t = len2 > 0 ? std::clamp(((q.x - a.x) * ex + (q.y - a.y) * ey) / len2, 0.0, 1.0) : 0.0;
      best = std::min(best, std::hypot(a.x + t * ex - q.x, a.y + t * ey - q.y));
    }
    worst = std::max(worst, best);
  }
  return worst;
}
double length_of(const std::vector<curves::Point>& c) {
  double l = 0;
  for (size_t i = 0; i + 1 < c.size(); ++i) l += std::hypot(c[i + 1].x - c[i].x, c[i + 1].y - c[i].y);
  return l;
}
double mean_x(const std::vector<curves::Point>& c) {
  double m = 0;
  for (const curves::Point& p : c) m += p.x;
  return m / std::max<size_t>(1, c.size());
}
double mean_y(const std::vector<curves::Point>& c) {
  double m = 0;
  for (const curves::Point& p : c) m += p.y;
  return m / std::max<size_t>(1, c.size());
}

// curve: fit meets its tolerance (reported and re-read from the written
// Bezier path), smooth and edit write SVG, bad input is one line.
TEST(Cli, CurveCommands) {
  std::string pts;
  for (int i = 0; i < 300; ++i)
    pts += std::to_string(i * 0.5) + "," + std::to_string(50 + 20 * std::sin(i * 0.03) + 3 * std::sin(i * 0.2)) + " ";
  std::ofstream(dir() + "/wave.svg") << "<svg xmlns=\"http://www.w3.org/2000/svg\"><polyline points=\"" << pts << "\"/></svg>";
  CommandResult f = run("curve fit " + dir() + "/wave.svg --tolerance 0.5 -o " + dir() + "/fit.svg");
  ASSERT_EQ(f.code, 0) << f.out;
  const double err = std::stod(f.out.substr(f.out.find("\"max_error\": ") + 13));
  EXPECT_LE(err, 0.5) << f.out;
  std::ifstream svg(dir() + "/fit.svg");
  std::stringstream text;
  text << svg.rdbuf();
  EXPECT_NE(text.str().find(" C "), std::string::npos);  // cubic Bezier out
  const std::vector<curves::Point> wave = read_curve(dir() + "/wave.svg");
  // The fit, re-measured from the written Bezier path (read back densely
  // sampled): every input point within the tolerance of it.
  EXPECT_LE(distance_from(wave, read_curve(dir() + "/fit.svg")), 0.5 + 1e-3);
  // smooth: the fine wiggle (amplitude 3) goes, the broad shape stays.
  ASSERT_EQ(run("curve smooth " + dir() + "/wave.svg --level 2.5 -o " + dir() + "/smooth.svg").code, 0);
  const std::vector<curves::Point> smooth = read_curve(dir() + "/smooth.svg");
  EXPECT_LT(length_of(smooth), 0.95 * length_of(wave)) << length_of(smooth) << " vs " << length_of(wave);
  EXPECT_LE(distance_from(wave, smooth), 6.0);
  // edit --move at level 0: a broad sweep edit raises much of the curve.
  ASSERT_EQ(run("curve edit " + dir() + "/wave.svg --level 0 --move 1:0,20 -o " + dir() + "/edit.txt").code, 0);
  const std::vector<curves::Point> edited = read_curve(dir() + "/edit.txt");
  EXPECT_GT(mean_y(edited), mean_y(wave) + 3) << mean_y(edited) << " vs " << mean_y(wave);
  EXPECT_NEAR(mean_x(edited), mean_x(wave), 5.0);
  // edit --character: the fine levels (>= 3) of the smoothed curve, which has
  // none, replace the input's: its wiggle goes, its sweep stays.
  ASSERT_EQ(run("curve edit " + dir() + "/wave.svg --level 3 --character " + dir() + "/smooth.svg -o " + dir() + "/ch.svg").code,
            0);
  const std::vector<curves::Point> character = read_curve(dir() + "/ch.svg");
  EXPECT_LT(length_of(character), 0.95 * length_of(wave)) << length_of(character) << " vs " << length_of(wave);
  EXPECT_LE(distance_from(wave, character), 6.0);
  // From the curve's own fit: the same curve, within about the fit's tolerance.
  ASSERT_EQ(run("curve edit " + dir() + "/wave.svg --level 3 --character " + dir() + "/fit.svg -o " + dir() + "/ch2.svg").code, 0);
  EXPECT_LE(distance_from(wave, read_curve(dir() + "/ch2.svg")), 1.0);
  std::ofstream(dir() + "/arc.svg") << "<svg><path d=\"M 0 0 A 5 5 0 0 1 10 0\"/></svg>";
  expect_one_line_error(run("curve fit " + dir() + "/arc.svg -o " + dir() + "/x.svg"), "not supported");
  std::ofstream(dir() + "/empty.svg") << "<svg><path d=\"\"/></svg>";
  expect_one_line_error(run("curve fit " + dir() + "/empty.svg -o " + dir() + "/x.svg"), "at least 2");
  std::ofstream(dir() + "/nan.txt") << "0 0\nnan 1\n";
  expect_one_line_error(run("curve smooth " + dir() + "/nan.txt -o " + dir() + "/x.svg"), "finite");
  EXPECT_FALSE(std::filesystem::exists(dir() + "/x.svg"));
  // A closed outline (an SVG polygon) goes through the periodic contour wavelets.
  std::string ring;
  for (int i = 0; i < 400; ++i) {
    const double t = 2 * M_PI * i / 400, r = 40 * (1 + 0.2 * std::sin(5 * t));
    ring += std::to_string(r * std::cos(t)) + "," + std::to_string(r * std::sin(t)) + " ";
  }
  std::ofstream(dir() + "/ring.svg") << "<svg><polygon points=\"" << ring << "\"/></svg>";
  CommandResult closed = run("curve fit " + dir() + "/ring.svg --tolerance 0.5 -o " + dir() + "/ring_fit.svg");
  ASSERT_EQ(closed.code, 0) << closed.out;
  EXPECT_NE(closed.out.find("\"closed\": true"), std::string::npos) << closed.out;
  EXPECT_LE(std::stod(closed.out.substr(closed.out.find("\"max_error\": ") + 13)), 0.5) << closed.out;
  std::ifstream ring_svg(dir() + "/ring_fit.svg");
  std::stringstream ring_text;
  ring_text << ring_svg.rdbuf();
  EXPECT_NE(ring_text.str().find(" Z\""), std::string::npos);
  // Re-measured from the written outline (closed: back to its first point).
  std::vector<curves::Point> ring_fit = read_curve(dir() + "/ring_fit.svg");
  ASSERT_FALSE(ring_fit.empty());
  ring_fit.push_back(ring_fit.front());
  EXPECT_LE(distance_from(read_curve(dir() + "/ring.svg"), ring_fit), 0.5 + 1e-3);
  ASSERT_EQ(run("curve smooth " + dir() + "/ring.svg --level 1.5 -o " + dir() + "/ring_smooth.txt").code, 0);
  expect_one_line_error(run("curve edit " + dir() + "/ring.svg --character " + dir() + "/wave.svg -o " + dir() + "/x.svg"),
                        "open curve");
}

// Two contours on one slice: the larger is tiled, the other reported.
TEST(Cli, SeveralContoursOnASlice) {
  std::ofstream(dir() + "/multi.txt") << "z 0\n0 0\n4 0\n4 4\n0 4\n\nz 0\n10 10\n11 10\n11 11\n\nz 1\n0 0\n3 0\n3 3\n";
  CommandResult r = run("tile " + dir() + "/multi.txt -o " + dir() + "/multi.obj --stats --method fku");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("several contours"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"vertices\": 7"), std::string::npos) << r.out;
}

TEST(Cli, StoreBadInput) {
  const std::string in = make_png("bad_in.png", 64, 48);
  const std::string out = dir() + "/bad.exr";
  // A slice of another size names that file.
  const std::string stack = dir() + "/odd_stack";
  std::filesystem::create_directories(stack);
  make_png("odd_stack/a1.png", 32, 32);
  make_png("odd_stack/a2.png", 33, 32);
  expect_one_line_error(run("build " + stack + " -o " + out + " -q"), "a2.png");
  // Unwritable output.
  expect_one_line_error(run("build " + in + " -o /proc/nope/x.exr -q"), "/proc/nope/x.exr");
  // A full disk (file-size limit): an error, and nothing left behind.
  const std::string big = dir() + "/big.exr";
  CommandResult r = run("build samples_never_exists.png -o " + big);
  EXPECT_NE(r.code, 0);
  const std::string cmd = std::string("bash -c 'ulimit -f 64; exec ") + LENSWAVE_BIN + " build " + make_png("large.png", 600, 500) +
                          " -o " + big + " -q --compression none'";
  const auto [status, text] = test::run_command(cmd);
  EXPECT_NE(status, 0) << text;
  EXPECT_EQ(lines(text), 1) << text;
  EXPECT_NE(text.find(big), std::string::npos) << text;
  EXPECT_FALSE(std::filesystem::exists(big));
  for (auto& e : std::filesystem::directory_iterator(dir()))
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
  // Raw specs and impossible ranges.
  expect_one_line_error(run("build " + in + " -o " + out + " --raw 4x4:uint8"), "--raw wants");
  expect_one_line_error(run("build " + in + " -o " + out + " --slices 2-3 -q"), "outside");
}

// Issue 21: a stack built --depthwise from the command line: exact, format
// 4 in info, a single slice back as it was; bad depthwise requests are one
// line each and leave no store.
TEST(Cli, DepthwiseStackEndToEnd) {
  const std::string stack = dir() + "/zstack";
  std::filesystem::create_directories(stack);
  for (int z = 0; z < 6; ++z) make_png("zstack/s" + std::to_string(z) + ".png", 70, 45, z / 2);
  const std::string store = dir() + "/zstack.lws";
  CommandResult r = run("build " + stack + " -o " + store + " -q --depthwise 2 --depthwise-filter bior2.2");
  ASSERT_EQ(r.code, 0) << r.out;
  r = run("verify " + stack + " " + store);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(lines(r.out), 6) << r.out;
  r = run("info " + store + " --json");
  for (const char* kv : {"\"format_version\": 4", "\"depthwise_levels\": 2", "\"depthwise_filter\": \"bior2.2\""})
    EXPECT_NE(r.out.find(kv), std::string::npos) << kv << " in " << r.out;
  ASSERT_EQ(run("reconstruct " + store + " --slice 5 -o " + dir() + "/zs5.png").code, 0);
  EXPECT_EQ(read_image(dir() + "/zs5.png").planes, read_image(stack + "/s5.png").planes);
  const std::string bad = dir() + "/zbad.lws";
  expect_one_line_error(run("build " + stack + " -o " + bad + " --depthwise 1 --slices 0-3 -q"), "--slices");
  expect_one_line_error(run("build " + stack + " -o " + bad + " --depthwise 1 --depthwise-filter nope -q"), "nope");
  expect_one_line_error(run("build " + stack + " -o " + bad + " --depthwise 1 --depthwise-context 9 -q"), "--depthwise-context");
  EXPECT_FALSE(std::filesystem::exists(bad));
}

// Issue 10: the compact store end to end: exact, described, windows and
// levels, lossy copies, merge, bench store, and its bad input.
TEST(Cli, CompactStoreEndToEnd) {
  const std::string in = make_png("compact.png", 203, 117, 3);
  const std::string store = dir() + "/compact.lws";
  CommandResult r = run("build " + in + " -o " + store + " -q --levels 4");
  ASSERT_EQ(r.code, 0) << r.out;
  r = run("verify " + in + " " + store);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("max abs error 0"), std::string::npos) << r.out;
  r = run("info " + store + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* kv : {"\"codec\": \"lw\"", "\"transform\": \"integer\"", "\"color\": \"rct\"", "\"format_version\": 3"})
    EXPECT_NE(r.out.find(kv), std::string::npos) << kv << " in " << r.out;
  const std::string back = dir() + "/compact_back.png";
  ASSERT_EQ(run("reconstruct " + store + " -o " + back).code, 0);
  EXPECT_EQ(read_image(back).planes, read_image(in).planes);
  // A window equals the crop of its level exactly.
  ASSERT_EQ(run("roi " + store + " --context-level 3 --at 5,0 --size 16 --levels 2 -o " + dir() + "/cw.exr").code, 0);
  ASSERT_EQ(run("reconstruct " + store + " --level 1 -o " + dir() + "/cl1.exr").code, 0);
  const Image w = read_image(dir() + "/cw.exr"), l1 = read_image(dir() + "/cl1.exr");
  ASSERT_EQ(w.width, 64);
  for (int c = 0; c < 3; ++c)
    for (int y = 0; y < 59; ++y)  // the level-1 image is 102x59: rows past 58 are padding
      for (int x = 0; x < 64; ++x)
        ASSERT_EQ(w.plane(c)[y * 64 + x], l1.plane(c)[y * l1.width + 20 + x]) << x << "," << y;
  // The float transform of the same input in a compact store, and the choices refused.
  ASSERT_EQ(run("build " + in + " -o " + dir() + "/cf.lws -q --transform float").code, 0);
  EXPECT_NE(run("info " + dir() + "/cf.lws --json").out.find("\"transform\": \"float\""), std::string::npos);
  expect_one_line_error(run("build " + in + " -o " + dir() + "/x.exr --transform integer"), "needs a .lws store");
  expect_one_line_error(run("build " + in + " -o " + dir() + "/x.png"), "stores are named .lws");
  expect_one_line_error(run("build " + in + " -o " + dir() + "/x.exr --codec lw"), "name it .lws");
  // Lossy copies stay compact and meet their target.
  r = run("compress " + store + " --l2-error 5 -o " + dir() + "/c_lossy.lws");
  ASSERT_EQ(r.code, 0) << r.out;
  r = run("verify " + in + " " + dir() + "/c_lossy.lws");
  ASSERT_EQ(r.code, 0) << r.out;
  const size_t at = r.out.find("relative L2 error ");
  ASSERT_NE(at, std::string::npos) << r.out;
  EXPECT_LE(std::stod(r.out.substr(at + 18)), 5.25) << r.out;
  expect_one_line_error(run("compress " + store + " --keep 0.5 -o " + dir() + "/x.exr"), ".lws store");
  // bench store: one JSON line with the issue's fields.
  r = run("bench store " + store + " --context-level 3 --levels 2 --size 8 --windows 3");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* key : {"\"roi_ms\"", "\"context_ms\"", "\"decode_mpix_s\"", "\"windows\": 3"})
    EXPECT_NE(r.out.find(key), std::string::npos) << r.out;
  // Damaged stores are one-line errors naming the file.
  std::string bytes;
  {
    std::ifstream f(store, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(f), {});
  }
  std::ofstream(dir() + "/cut.lws", std::ios::binary) << bytes.substr(0, bytes.size() - 100);
  expect_one_line_error(run("info " + dir() + "/cut.lws"), "cut.lws");
  std::string flipped = bytes;
  for (size_t i = 100; i < 400; i += 37) flipped[i] = static_cast<char>(flipped[i] ^ 0x33);
  std::ofstream(dir() + "/flip.lws", std::ios::binary) << flipped;
  expect_one_line_error(run("verify " + in + " " + dir() + "/flip.lws"), "corrupt");
  for (auto& e : std::filesystem::directory_iterator(dir()))
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
}

}  // namespace
}  // namespace lw

namespace lw {
namespace {

std::string read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

void put_u32(std::string* s, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) (*s)[at + i] = static_cast<char>((v >> (8 * i)) & 0xff);
}

// Issue 11, defect 1: a store whose tile description disagrees with what
// the store is was a double free or wrong pixels; now refused on open.
TEST(Cli, DamagedTileDescriptionIsRefused) {
  const std::string store = dir() + "/tiles.exr";
  ASSERT_EQ(run("build " + std::string(LENSWAVE_SOURCE_DIR) + "/samples/astronaut.png -o " + store + " -q").code, 0);
  const std::string good = read_bytes(store);
  const size_t at = good.find(std::string("tiles\0tiledesc\0", 15));
  ASSERT_NE(at, std::string::npos);
  const size_t xsize = at + 15 + 4;  // after the attribute's size field
  for (auto [w, h] : std::vector<std::pair<uint32_t, uint32_t>>{{64, 100}, {65, 65}, {1000, 1000}, {32, 32}}) {
    std::string bad = good;
    put_u32(&bad, xsize, w);
    put_u32(&bad, xsize + 4, h);
    const std::string path = dir() + "/tiles_" + std::to_string(w) + "x" + std::to_string(h) + ".exr";
    write_bytes(path, bad);
    const std::string why = w == h ? "lenswave.tileSize" : "tiles";
    expect_one_line_error(run("reconstruct " + path + " -o " + dir() + "/t.png"), why);
    expect_one_line_error(run("roi " + path + " --context-level 3 --at 0,0 --levels 1 -o " + dir() + "/t.exr"), why);
    expect_one_line_error(run("verify " + std::string(LENSWAVE_SOURCE_DIR) + "/samples/astronaut.png " + path), why);
    // A damaged store is not taken for a plain EXR image.
    expect_one_line_error(run("contours " + path + " --iso 100 -o " + dir() + "/t.txt"), why);
  }
  EXPECT_FALSE(std::filesystem::exists(dir() + "/t.png"));
}

// Defect 8 (last part) and 10: a damaged string attribute's size field, and
// a filter name of NUL bytes.
TEST(Cli, DamagedHeaderAttributesAreRefused) {
  const std::string store = dir() + "/attrs.exr";
  ASSERT_EQ(run("build " + make_png("attrs.png", 96, 64) + " -o " + store + " -q").code, 0);
  const std::string good = read_bytes(store);
  const size_t at = good.find(std::string("lenswave.filter\0string\0", 23));
  ASSERT_NE(at, std::string::npos);
  std::string huge = good;
  put_u32(&huge, at + 23, 0x7ffffff0);
  write_bytes(dir() + "/huge_attr.exr", huge);
  const CommandResult r = run("info " + dir() + "/huge_attr.exr");
  expect_one_line_error(r, "claims 2147483632 bytes");
  std::string nul = good;
  const uint32_t n = static_cast<unsigned char>(good[at + 23]);
  for (uint32_t i = 0; i < n; ++i) nul[at + 27 + i] = '\0';
  write_bytes(dir() + "/nul_filter.exr", nul);
  expect_one_line_error(run("info " + dir() + "/nul_filter.exr"), "filter set '\\x00");
}

// --fit resample resizes to m * 2^L and back: verify reports the loss, as
// for a compressed store, instead of calling the store broken.
TEST(Cli, VerifyOfAResampledBuildReportsItsLoss) {
  const std::string in = make_png("resample.png", 77, 45);
  const std::string store = dir() + "/resample.lws";
  ASSERT_EQ(run("build " + in + " --fit resample -o " + store + " -q").code, 0);
  const CommandResult v = run("verify " + in + " " + store);
  ASSERT_EQ(v.code, 0) << v.out;
  EXPECT_NE(v.out.find("relative L2 error "), std::string::npos) << v.out;
  EXPECT_NE(v.out.find("lossy store: resampled to 78x46 by --fit resample"), std::string::npos) << v.out;
  // A padded build of the same image is still checked exactly.
  ASSERT_EQ(run("build " + in + " -o " + store + " -q").code, 0);
  const CommandResult p = run("verify " + in + " " + store);
  ASSERT_EQ(p.code, 0) << p.out;
  EXPECT_NE(p.out.find("slice 0: max abs error 0 "), std::string::npos) << p.out;
}

// Defects 2 and 8: numbers out of range are one-line user errors.
TEST(Cli, NumbersOutOfRangeAreOneLineErrors) {
  const std::string in = make_png("nums.png", 128, 96);
  const std::string store = dir() + "/nums.lws";
  ASSERT_EQ(run("build " + in + " -o " + store + " -q").code, 0);
  const std::string roi = "roi " + store + " --context-level 2 --levels 1 -o " + dir() + "/n.exr ";
  expect_one_line_error(run(roi + "--at 2147483647,0 --size 1"), "not inside");
  expect_one_line_error(run(roi + "--at 0,2147483647 --size 1"), "not inside");
  expect_one_line_error(run(roi + "--at 99999999999,0"), "--at wants X,Y");
  expect_one_line_error(run(roi + "--at 1,2,3"), "--at wants X,Y");
  expect_one_line_error(run(roi + "--at 0,0 --keep nan"), "--keep");
  expect_one_line_error(run(roi + "--at 0,0 --size 0"), "--size");
  const std::string out = " -o " + dir() + "/nums2.lws -q";
  expect_one_line_error(run("build " + in + out + " --slices 99999999999-99999999999"), "--slices wants");
  expect_one_line_error(run("build " + in + out + " --slices 3-1"), "--slices wants");
  expect_one_line_error(run("build " + in + out + " --levels -1"), "--levels");
  expect_one_line_error(run("build " + in + out + " --levels 0"), "--levels");
  expect_one_line_error(run("build " + in + out + " --spacing nan,1,1"), "--spacing");
  EXPECT_FALSE(std::filesystem::exists(dir() + "/nums2.lws"));
  const std::string lossy = dir() + "/nums_lossy.lws";
  for (const char* keep : {"-1", "nan", "inf", "1.5", "abc"})
    expect_one_line_error(run("compress " + store + " -o " + lossy + " --keep " + keep), "--keep");
  expect_one_line_error(run("compress " + store + " -o " + lossy + " --l2-error -3"), "--l2-error");
  EXPECT_FALSE(std::filesystem::exists(lossy));
  // --help still prints the whole help.
  const CommandResult help = run("roi --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_GT(lines(help.out), 5);
}

// Issue 22 item 5: a mistyped command is named, with the closest command;
// a word close to none lists them. Never CLI11's "A subcommand is required".
TEST(Cli, UnknownCommandNamesItselfAndTheClosest) {
  CommandResult r = run("recontruct x.lws -o y.tif");
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(r.out, "lenswave: unknown command 'recontruct'; did you mean 'reconstruct'?\n");
  r = run("biuld in.png -o out.lws");  // a transposition is one edit
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(r.out, "lenswave: unknown command 'biuld'; did you mean 'build'?\n");
  r = run("recon x.lws");  // a prefix
  EXPECT_EQ(r.out, "lenswave: unknown command 'recon'; did you mean 'reconstruct'?\n");
  r = run("foo x");
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(lines(r.out), 1) << r.out;
  EXPECT_EQ(r.out.rfind("lenswave: unknown command 'foo'; the commands are ", 0), 0u) << r.out;
  for (const char* cmd : {"build", "reconstruct", "info", "view"})
    EXPECT_NE(r.out.find(cmd), std::string::npos) << cmd << ": " << r.out;
  EXPECT_EQ(r.out.find("did you mean"), std::string::npos) << r.out;
  // Real commands and options are left to the parser.
  EXPECT_EQ(run("filters").code, 0);
  EXPECT_EQ(run("--help").code, 0);
}

// Defects 5 and 9: an output that is an input, or an extension that does
// not say what is written, is refused and the input is left as it was.
TEST(Cli, OutputsNeverReplaceInputsAndMatchTheirExtension) {
  const std::string in = make_png("same.png", 64, 48);
  const std::string before = read_bytes(in);
  expect_one_line_error(run("build " + in + " -o " + in + " -q"), "is also an input");
  EXPECT_EQ(read_bytes(in), before);
  const std::string store = dir() + "/same.exr";
  ASSERT_EQ(run("build " + in + " -o " + store + " -q").code, 0);
  const std::string store_bytes = read_bytes(store);
  expect_one_line_error(run("compress " + store + " --keep 0.5 -o " + store), "is also an input");
  std::filesystem::remove(dir() + "/same_link.exr");
  std::filesystem::create_symlink(store, dir() + "/same_link.exr");
  expect_one_line_error(run("compress " + store + " --keep 0.5 -o " + dir() + "/same_link.exr"), "is also an input");
  expect_one_line_error(run("reconstruct " + store + " -o " + store), "is also an input");
  expect_one_line_error(run("merge " + store + " -o " + store), "is also an input");
  EXPECT_EQ(read_bytes(store), store_bytes);
  expect_one_line_error(run("build " + in + " -o " + dir() + "/out.png -q"), "out.png");
  EXPECT_FALSE(std::filesystem::exists(dir() + "/out.png"));
  expect_one_line_error(run("contours " + in + " --iso 100 -o " + dir() + "/c.pdf"), ".txt");
  EXPECT_FALSE(std::filesystem::exists(dir() + "/c.pdf"));
}

}  // namespace
}  // namespace lw

namespace lw {
namespace {

// Fuzz finding F2: stores whose string attribute sizes were mutated to ~2^31
// made OpenEXR allocate gigabytes before failing. The header walk refuses
// them from the header alone (the replay test cannot see time or memory).
TEST(Cli, FuzzedAttributeSizesAreRefusedFromTheHeader) {
  const std::string dir = std::string(LENSWAVE_SOURCE_DIR) + "/tests/fuzz/store/regressions";
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().filename().string().rfind("exr_string_attribute_size", 0) != 0) continue;
    ++n;
    expect_one_line_error(run("info " + e.path().string()), "damaged OpenEXR header");
  }
  EXPECT_GE(n, 6);
}


// The command runs itself again with huge-page malloc tunables
// (cli/huge_page_heap.h); what it starts must still see the caller's
// environment, whether GLIBC_TUNABLES was set or not.
TEST(Cli, ProgramsItStartsSeeTheCallersEnvironment) {
  const std::filesystem::path bin = dir() + "/env_check";
  std::filesystem::create_directories(bin);
  std::filesystem::copy_file(LENSWAVE_BIN, bin / "lenswave", std::filesystem::copy_options::overwrite_existing);
  {  // `lenswave view X` starts the lenswave-view next to it with X.
    std::ofstream viewer(bin / "lenswave-view");
    viewer << "#!/bin/sh\n{ echo \"T=${GLIBC_TUNABLES-unset}\"; echo \"M=${LENSWAVE_HUGE_PAGE_HEAP-unset}\"; } > \"$1\"\n";
  }
  std::filesystem::permissions(bin / "lenswave-view", std::filesystem::perms::owner_all);
  const auto seen = [&](const std::string& env) {
    const std::string report = (bin / "seen.txt").string();
    std::filesystem::remove(report);
    const auto [code, out] = test::run_command(env + " " + (bin / "lenswave").string() + " view " + report);
    EXPECT_EQ(code, 0) << out;
    std::ifstream f(report);
    std::stringstream text;
    text << f.rdbuf();
    return text.str();
  };
  EXPECT_EQ(seen("env -u GLIBC_TUNABLES"), "T=unset\nM=unset\n");
  EXPECT_EQ(seen("env GLIBC_TUNABLES=glibc.malloc.perturb=0"), "T=glibc.malloc.perturb=0\nM=unset\n");
  // A caller that chose glibc.malloc.hugetlb itself is left as it is.
  EXPECT_EQ(seen("env GLIBC_TUNABLES=glibc.malloc.hugetlb=0"), "T=glibc.malloc.hugetlb=0\nM=unset\n");
}

}  // namespace
}  // namespace lw
