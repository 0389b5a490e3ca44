// The README's promise "memory does not grow with the image": the real
// `lenswave build` of an image several times larger than the memory it is
// given, in a child whose address space is capped (RLIMIT_AS).
//
// The build streams, and so do reconstruct and verify (band by band),
// compress --keep, compress --l2-error and roi --keep (passes, then
// strips or bands): each
// gets the same limit with an image whose whole-slice path would need
// several times more, whatever the store's layout or fit; where even one
// band cannot fit (a very wide image), the command says in one line how
// much it needs.
//
// RLIMIT_AS cannot bound an ASan process (its shadow reserves terabytes), so
// these tests skip in sanitizer builds.
#include <gtest/gtest.h>

#include <cstdint>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "io/image_io.h"
#include "tests/test_util.h"

namespace lw {
namespace {

// 64 MiB of uint8 samples, 256 MiB of int32 or float32 coefficients.
constexpr int kSide = 8192;
// Address space of the whole process, its ~40 MiB of libraries included:
// 1.5x the input file, 3/8 of its coefficients. The .lws build takes about
// 20 MiB of RSS and passes down to 48 MiB (measured with prlimit); the
// margin is for other machines' libraries. A build that holds the image
// (main's standard and nonstandard layouts held the slice) takes 1.1 GiB
// and fails here. (--fit resample streams too, but OpenImageIO's libraries
// alone take more address space than this: bench/layout_build_rss.sh.)
constexpr long long kLimit = 96LL << 20;

// The environment of the child: pools of 8 threads whatever this machine
// has, so that a machine with more cores does not find a test that passed
// on two (CI once did). Each thread's stack and each malloc arena reserve
// address space they never touch; the CLI shrinks both under a limit and
// skips its huge-page heap there (cli/address_space_limit.h). What threads
// really use grows with their number: about 1.3 MiB each of scratch.
const std::vector<std::string> kEnv = {"LENSWAVE_THREADS=8"};

// A kSide x kSide raw uint8 file with structure in every row (not constant,
// so the transform has details to code).
std::string raw_image(const std::string& dir, int side = kSide) {
  const std::string path = dir + "/big" + std::to_string(side) + ".raw";
  FILE* f = std::fopen(path.c_str(), "wb");
  std::vector<uint8_t> row(side);
  for (int y = 0; y < side; ++y) {
    for (int x = 0; x < side; ++x) row[x] = static_cast<uint8_t>((x * 7 + y * 13) ^ ((x >> 5) * (y >> 5)));
    std::fwrite(row.data(), 1, row.size(), f);
  }
  std::fclose(f);
  return path;
}

test::ChildResult run_limited(const std::vector<std::string>& argv, long long limit) {
  test::ChildLimits limits;
  limits.address_space_bytes = limit;
  limits.seconds = 120;
  return test::run_program(argv, limits, kEnv);
}

test::ChildResult build(const std::string& in, const std::string& out, long long limit,
                        const std::vector<std::string>& extra = {}) {
  std::vector<std::string> argv = {LENSWAVE_BIN, "build", in,
                                   "--raw", std::to_string(kSide) + "x" + std::to_string(kSide) + "x1:uint8",
                                   "-o", out, "--threads", "2", "--quiet"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  test::ChildLimits limits;
  limits.address_space_bytes = limit;
  limits.seconds = 120;
  return test::run_program(argv, limits, kEnv);
}

TEST(BoundedMemory, BuildOfAnImageLargerThanItsMemory) {
  if (test::kSanitized) GTEST_SKIP() << "RLIMIT_AS does not bound an ASan process";
  const std::string dir = test::temp_dir("bounded_memory");
  const std::string in = raw_image(dir);
  for (const char* ext : {"lws", "exr"}) {
    SCOPED_TRACE(ext);
    const std::string out = dir + "/big." + ext;
    // OpenEXR's zip takes 10 s here; the memory does not depend on it.
    const test::ChildResult r = build(in, out, kLimit, ext == std::string("exr") ? std::vector<std::string>{"--compression", "none"}
                                                                                 : std::vector<std::string>{});
    ASSERT_TRUE(r.ok()) << "build under a " << (kLimit >> 20) << " MiB address-space limit: " << r.describe();
    EXPECT_LT(r.max_rss_kib * 1024, kLimit) << r.describe();
    // It wrote the whole image: the store reads back as 8192 x 8192.
    const auto [code, info] = test::run_command(std::string(LENSWAVE_BIN) + " info " + out);
    EXPECT_EQ(code, 0) << info;
    EXPECT_NE(info.find("8192"), std::string::npos) << info;
    std::remove(out.c_str());
  }
}

// 4096 x 4096: the whole-slice path took 24 bytes a pixel (400 MB) for
// either command; by bands they stay under the build's limit.
constexpr int kReconstructSide = 4096;

TEST(BoundedMemory, ReconstructAndVerifyOfAStoreLargerThanTheirMemory) {
  if (test::kSanitized) GTEST_SKIP() << "RLIMIT_AS does not bound an ASan process";
  const std::string dir = test::temp_dir("bounded_memory_reconstruct");
  const std::string in = raw_image(dir, kReconstructSide);
  const std::string raw = std::to_string(kReconstructSide) + "x" + std::to_string(kReconstructSide) + "x1:uint8";
  const std::string store = dir + "/big.lws";
  ASSERT_EQ(test::run_command(std::string(LENSWAVE_BIN) + " build " + in + " --raw " + raw + " -o " + store + " --quiet").first, 0);
  // .exr outputs: written with OpenEXR, which fits the limit (OpenImageIO's
  // ~260 libraries alone take more address space than it).
  for (const char* level : {"0", "1"}) {
    SCOPED_TRACE(level);
    const std::string out = dir + "/level" + level + ".exr";
    const test::ChildResult r = run_limited({LENSWAVE_BIN, "reconstruct", store, "--level", level, "-o", out}, kLimit);
    ASSERT_TRUE(r.ok()) << "reconstruct under a " << (kLimit >> 20) << " MiB address-space limit: " << r.describe();
    EXPECT_LT(r.max_rss_kib * 1024, kLimit) << r.describe();
    // Every pixel of level 0 (uint8 as half / 255, as write_image writes
    // it), the size of level 1.
    const Image back = read_image(out);
    ASSERT_EQ(back.width, kReconstructSide >> std::stoi(level));
    ASSERT_EQ(back.height, kReconstructSide >> std::stoi(level));
    if (level != std::string("0")) continue;
    FILE* f = std::fopen(in.c_str(), "rb");
    std::vector<uint8_t> want(static_cast<size_t>(kReconstructSide) * kReconstructSide);
    ASSERT_EQ(std::fread(want.data(), 1, want.size(), f), want.size());
    std::fclose(f);
    for (size_t i = 0; i < want.size(); ++i) ASSERT_EQ(std::lrint(back.planes[i] * 255), want[i]) << "pixel " << i;
  }
  const test::ChildResult v = run_limited({LENSWAVE_BIN, "verify", in, store, "--raw", raw}, kLimit);
  ASSERT_TRUE(v.ok()) << "verify under a " << (kLimit >> 20) << " MiB address-space limit: " << v.describe();
  EXPECT_LT(v.max_rss_kib * 1024, kLimit) << v.describe();
  EXPECT_NE(v.out.find("slice 0: max abs error 0"), std::string::npos) << v.out;
}

// compress --keep (passes over the store's strips, then the thresholded
// strips written), compress --l2-error (the same passes, and the slice
// reconstructed band by band for each round's error) and roi --keep of the whole level-0 window (the threshold
// streamed over the footprint, then bands): the whole-slice paths needed
// about 40 bytes a coefficient (640 MiB) and 24 bytes a pixel; both now
// stay under the build's limit.
TEST(BoundedMemory, CompressAndRoiKeepOfAStoreLargerThanTheirMemory) {
  if (test::kSanitized) GTEST_SKIP() << "RLIMIT_AS does not bound an ASan process";
  const std::string dir = test::temp_dir("bounded_memory_keep");
  const std::string in = raw_image(dir, kReconstructSide);
  const std::string raw = std::to_string(kReconstructSide) + "x" + std::to_string(kReconstructSide) + "x1:uint8";
  const std::string store = dir + "/big.lws";
  ASSERT_EQ(test::run_command(std::string(LENSWAVE_BIN) + " build " + in + " --raw " + raw + " --levels 3 -o " + store +
                              " --quiet")
                .first,
            0);
  const std::string lossy = dir + "/lossy.lws";
  const test::ChildResult c = run_limited({LENSWAVE_BIN, "compress", store, "--keep", "0.1", "-o", lossy}, kLimit);
  ASSERT_TRUE(c.ok()) << "compress under a " << (kLimit >> 20) << " MiB address-space limit: " << c.describe();
  EXPECT_LT(c.max_rss_kib * 1024, kLimit) << c.describe();
  EXPECT_NE(c.out.find("\"kept_fraction\": 0.1"), std::string::npos) << c.out;
  const auto [code, info] = test::run_command(std::string(LENSWAVE_BIN) + " info " + lossy);
  EXPECT_EQ(code, 0) << info;
  EXPECT_LT(std::filesystem::file_size(lossy), std::filesystem::file_size(store));
  // compress --l2-error: its search's passes and band reconstructions (the
  // whole-slice search needed about 32 bytes a coefficient, 512 MiB).
  const std::string by_error = dir + "/by_error.lws";
  const test::ChildResult e = run_limited({LENSWAVE_BIN, "compress", store, "--l2-error", "5", "-o", by_error}, kLimit);
  ASSERT_TRUE(e.ok()) << "compress --l2-error under a " << (kLimit >> 20) << " MiB address-space limit: " << e.describe();
  EXPECT_LT(e.max_rss_kib * 1024, kLimit) << e.describe();
  const size_t at = e.out.find("\"max_relative_l2_error\": ");
  ASSERT_NE(at, std::string::npos) << e.out;
  const double err = std::stod(e.out.substr(at + 25));
  EXPECT_GT(err, 0.03) << e.out;  // close to the target, from below
  EXPECT_LE(err, 0.05) << e.out;
  EXPECT_LT(std::filesystem::file_size(by_error), std::filesystem::file_size(store));
  // The whole level 0 as one window of level 3, 3 levels up, from a tenth
  // of its coefficients.
  // To .tif under the build's limit: an OpenEXR output's PIZ writer threads
  // each take a malloc arena (64 MiB of address space, however little they
  // touch), so whether a float32 .exr fits the limit depended on how the
  // threads raced (it failed now and then at 128 MiB, with RSS near 40).
  // The whole-window path needed about 24 bytes a pixel, 384 MiB.
  const long long window_limit = kLimit;
  const std::string window = dir + "/window.tif";
  const test::ChildResult r = run_limited({LENSWAVE_BIN, "roi", store, "--context-level", "3", "--at", "0,0", "--size",
                                           std::to_string(kReconstructSide >> 3), "--levels", "3", "--keep", "0.1", "-o",
                                           window},
                                          window_limit);
  ASSERT_TRUE(r.ok()) << "roi --keep under a " << (window_limit >> 20) << " MiB address-space limit: " << r.describe();
  EXPECT_LT(r.max_rss_kib * 1024, kLimit) << r.describe();
  const Image back = read_image(window);
  EXPECT_EQ(back.width, kReconstructSide);
  EXPECT_EQ(back.height, kReconstructSide);
}

// What OpenImageIO's libraries add, address space and RSS (measured: 400-512
// and ~110 MiB).
constexpr long long kOiio = 544LL << 20, kOiioRss = 128LL << 20;

// Issue 20: the standard and nonstandard layouts stream as well (a ring of
// full-width rows per level for standard), into either store; so does
// --fit resample (band by band through OpenImageIO's resize, whose
// libraries get their allowance on top), where main's whole-slice build
// held 4 copies of the slice (1 GiB at 8097^2).
TEST(BoundedMemory, BuildOfOtherLayoutsAndResampledLargerThanItsMemory) {
  if (test::kSanitized) GTEST_SKIP() << "RLIMIT_AS does not bound an ASan process";
  const std::string dir = test::temp_dir("bounded_memory_layout_builds");
  const std::string in = raw_image(dir);
  for (const char* layout : {"standard", "nonstandard"})
    for (const char* ext : {"lws", "exr"}) {
      SCOPED_TRACE(std::string(layout) + " " + ext);
      const std::string out = dir + "/big." + ext;
      std::vector<std::string> extra = {"--layout", layout};
      if (ext == std::string("exr")) extra.insert(extra.end(), {"--compression", "none"});
      const test::ChildResult r = build(in, out, kLimit, extra);
      ASSERT_TRUE(r.ok()) << "build under a " << (kLimit >> 20) << " MiB address-space limit: " << r.describe();
      EXPECT_LT(r.max_rss_kib * 1024, kLimit) << r.describe();
      const auto [code, info] = test::run_command(std::string(LENSWAVE_BIN) + " info " + out);
      EXPECT_EQ(code, 0) << info;
      EXPECT_NE(info.find(layout), std::string::npos) << info;
      std::remove(out.c_str());
    }
  // Resampled: 8097 is resized to 8096 (8192 would stay 8192).
  const int side = kSide - 95;
  const std::string small = raw_image(dir, side);
  const std::string out = dir + "/resampled.lws";
  test::ChildLimits limits;
  limits.address_space_bytes = kLimit + kOiio;
  limits.seconds = 300;  // OpenImageIO's resize: about 30 s of CPU here
  const test::ChildResult r = test::run_program(
      {LENSWAVE_BIN, "build", small, "--raw", std::to_string(side) + "x" + std::to_string(side) + "x1:uint8", "-o",
       out, "--fit", "resample", "--threads", "2", "--quiet"},
      limits, kEnv);
  ASSERT_TRUE(r.ok()) << "resampled build under a " << ((kLimit + kOiio) >> 20) << " MiB limit: " << r.describe();
  EXPECT_LT(r.max_rss_kib * 1024, kLimit + kOiioRss) << r.describe();
  const auto [code, info] = test::run_command(std::string(LENSWAVE_BIN) + " info " + out);
  EXPECT_EQ(code, 0) << info;
  EXPECT_NE(info.find("resample"), std::string::npos) << info;
}

// The standard and nonstandard layouts and a --fit resample build (built
// here without a limit) reconstruct and verify
// by bands too: the whole-slice path needed 24 bytes a pixel (400 MB).
TEST(BoundedMemory, ReconstructAndVerifyOfOtherLayoutsAndResampledStores) {
  if (test::kSanitized) GTEST_SKIP() << "RLIMIT_AS does not bound an ASan process";
  const std::string dir = test::temp_dir("bounded_memory_layouts");
  for (const char* options : {"--layout standard", "--layout nonstandard", "--fit resample --levels 3"}) {
    SCOPED_TRACE(options);
    const bool resampled = std::string(options).find("resample") != std::string::npos;
    // Resampled: 4001 is resized to 4000 and back (4096 would stay 4096).
    const int side = resampled ? kReconstructSide - 95 : kReconstructSide;
    const std::string in = raw_image(dir, side);
    const std::string raw = std::to_string(side) + "x" + std::to_string(side) + "x1:uint8";
    const std::string store = dir + "/store.exr";
    ASSERT_EQ(test::run_command(std::string(LENSWAVE_BIN) + " build " + in + " --raw " + raw + " " + options + " -o " +
                                store + " --compression none --quiet")
                  .first,
              0);
    for (const char* level : {"0", "1"}) {
      SCOPED_TRACE(level);
      const std::string out = dir + "/level" + level + ".exr";
      // A resampled level 0 is resized by OpenImageIO, whose ~260
      // libraries reserve 400-512 MiB of address space and take about 110
      // MiB of RSS (measured): theirs on top of the build's limit, less
      // than the whole path's 24 bytes a pixel more.
      const bool oiio = resampled && level == std::string("0");
      const long long limit = oiio ? kLimit + kOiio : kLimit;
      const test::ChildResult r = run_limited({LENSWAVE_BIN, "reconstruct", store, "--level", level, "-o", out}, limit);
      ASSERT_TRUE(r.ok()) << "reconstruct under a " << (limit >> 20) << " MiB address-space limit: " << r.describe();
      EXPECT_LT(r.max_rss_kib * 1024, oiio ? kLimit + kOiioRss : kLimit) << r.describe();
      const Image back = read_image(out);
      const int size = level == std::string("0") ? side : 4000 >> 1;
      EXPECT_EQ(back.width, resampled ? size : side >> std::stoi(level));
      EXPECT_EQ(back.height, resampled ? size : side >> std::stoi(level));
      std::remove(out.c_str());
    }
    const test::ChildResult v =
        run_limited({LENSWAVE_BIN, "verify", in, store, "--raw", raw}, resampled ? kLimit + kOiio : kLimit);
    // A resampled build is not lossless: verify reports its relative L2
    // error as a lossy store's (exit 0; main since 4906a01), or its first
    // difference (exit 1; before).
    const bool reported = resampled ? (v.code == 0 && v.out.find("slice 0: relative L2 error") != std::string::npos) ||
                                          (v.code == 1 && v.out.find("slice 0: first difference at pixel") != std::string::npos)
                                    : v.code == 0 && v.out.find("slice 0: max abs error 0") != std::string::npos;
    EXPECT_TRUE(reported) << "verify under a " << (kLimit >> 20) << " MiB address-space limit: " << v.describe();
    EXPECT_LT(v.max_rss_kib * 1024, resampled ? kLimit + kOiioRss : kLimit) << v.describe();
    std::remove(store.c_str());
  }
}

// Bands are a tile row high at least: a very wide image's band needs more
// than the limit. That fails with one line saying what it needs and what
// to use instead (not "std::bad_alloc"), and no output left behind.
TEST(BoundedMemory, RunningOutOfMemorySaysWhatItNeeds) {
  if (test::kSanitized) GTEST_SKIP() << "RLIMIT_AS does not bound an ASan process";
  const std::string dir = test::temp_dir("bounded_memory_oom");
  constexpr int kWide = 1 << 18, kHigh = 64;  // 16 MiB of samples; a 64-row float band of it: 64 MiB
  const std::string in = dir + "/wide.raw";
  {
    FILE* f = std::fopen(in.c_str(), "wb");
    std::vector<uint8_t> row(kWide);
    for (int y = 0; y < kHigh; ++y) {
      for (int x = 0; x < kWide; ++x) row[x] = static_cast<uint8_t>(x * 7 + y * 13);
      std::fwrite(row.data(), 1, row.size(), f);
    }
    std::fclose(f);
  }
  const std::string raw = std::to_string(kWide) + "x" + std::to_string(kHigh) + "x1:uint8";
  const std::string store = dir + "/wide.lws";
  ASSERT_EQ(test::run_command(std::string(LENSWAVE_BIN) + " build " + in + " --raw " + raw + " --levels 2 -o " + store +
                              " --quiet")
                .first,
            0);
  const std::string out = dir + "/out.exr";
  const test::ChildResult r = run_limited({LENSWAVE_BIN, "reconstruct", store, "-o", out}, kLimit);
  EXPECT_EQ(r.code, 1) << r.describe();
  EXPECT_NE(r.out.find("lenswave: reconstruct: " + store + ": out of memory: level 0 (" + std::to_string(kWide) + "x" +
                       std::to_string(kHigh) + ") needs about "),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("MiB"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("use --level 1"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("bad_alloc"), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace lw
