// The README's promise "memory does not grow with the image": the real
// `lenswave build` of an image several times larger than the memory it is
// given, in a child whose address space is capped (RLIMIT_AS).
//
// Only the build streams today; reconstruct and verify hold a whole slice
// and get a test like this one when they stream.
//
// RLIMIT_AS cannot bound an ASan process (its shadow reserves terabytes), so
// these tests skip in sanitizer builds.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "tests/test_util.h"

namespace lw {
namespace {

// 64 MiB of uint8 samples, 256 MiB of int32 or float32 coefficients.
constexpr int kSide = 8192;
// Address space of the whole process, its ~40 MiB of libraries included:
// 1.5x the input file, 3/8 of its coefficients. The .lws build takes about
// 20 MiB of RSS and passes down to 48 MiB (measured with prlimit); the
// margin is for other machines' libraries. A build that holds the image
// (--fit resample, which does not stream) takes 1.1 GiB and fails here.
constexpr long long kLimit = 96LL << 20;

// The environment of the child: the CLI would re-exec itself once with
// glibc.malloc.hugetlb=1 and a 64 MiB top_pad (cli/huge_page_heap.cpp),
// which alone reserves the limit (it aborts under it); naming hugetlb (0,
// glibc's default) in GLIBC_TUNABLES keeps it from doing so, and two
// malloc arenas keep glibc's 64 MiB-per-thread arena reservations from
// counting against the limit in place of the image.
const std::vector<std::string> kEnv = {"GLIBC_TUNABLES=glibc.malloc.hugetlb=0:glibc.malloc.arena_max=2"};

// A kSide x kSide raw uint8 file with structure in every row (not constant,
// so the transform has details to code).
std::string raw_image(const std::string& dir) {
  const std::string path = dir + "/big.raw";
  FILE* f = std::fopen(path.c_str(), "wb");
  std::vector<uint8_t> row(kSide);
  for (int y = 0; y < kSide; ++y) {
    for (int x = 0; x < kSide; ++x) row[x] = static_cast<uint8_t>((x * 7 + y * 13) ^ ((x >> 5) * (y >> 5)));
    std::fwrite(row.data(), 1, row.size(), f);
  }
  std::fclose(f);
  return path;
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

}  // namespace
}  // namespace lw
