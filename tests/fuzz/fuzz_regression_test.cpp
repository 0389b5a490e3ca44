// Every file of every fuzz target's corpus/ and regressions/ folder through
// that target, in the ordinary builds (gcc Release, and ASan + UBSan): the
// seeds keep working and every crash the fuzzer found stays fixed.
// pending/ holds reproducers of findings not yet fixed; the DISABLED_ test
// replays them (--gtest_also_run_disabled_tests); a fixed one moves to
// regressions/.
//
// The targets return 0 whatever happens, so each file runs in a child of its
// own under limits in the spirit of libFuzzer's -timeout, -malloc_limit_mb
// and -rss_limit_mb: a crash, an escaping exception, an input that takes too
// long, one allocation over the limit, or an allocation that fails (the
// child's address space is capped with RLIMIT_AS) fails the file, and so
// does a peak RSS over the limit. A reader that would ask for gigabytes and
// then refuse the input when the allocation fails is a finding too: without
// a limit it takes the memory. Under ASan (no RLIMIT_AS, no malloc of our
// own) its allocator enforces the single-allocation limit
// (__asan_default_options below) and the peak RSS is checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <malloc.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <string>
#include <vector>

#include "tests/fuzz/fuzz_input.h"
#include "tests/fuzz/fuzz_targets.h"
#include "tests/test_util.h"

// One allocation larger than this is a finding (libFuzzer: -malloc_limit_mb).
constexpr size_t kMallocLimitBytes = size_t{1} << 30;

#if LENSWAVE_TEST_SANITIZED
extern "C" const char* __asan_default_options() { return "max_allocation_size_mb=1024:allocator_may_return_null=0"; }
#elif defined(__GLIBC__)
// glibc's allocator under our names, so that every library of the child
// (libpng, libtiff, OpenEXR, ...) allocates through these checks. Armed in
// the replay's children only.
namespace {
std::atomic<bool> armed{false};
void allocation_finding(const char* what, size_t n) {
  char msg[160];
  const int len = std::snprintf(msg, sizeof msg, "fuzz replay: %s of %zu bytes (limit %zu, address space capped)\n", what,
                                n, kMallocLimitBytes);
  if (len > 0) (void)!write(2, msg, static_cast<size_t>(len));
  _exit(5);
}
}  // namespace
extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void* malloc(size_t n) {
  if (!armed.load(std::memory_order_relaxed)) return __libc_malloc(n);
  if (n > kMallocLimitBytes) allocation_finding("an allocation", n);
  void* p = __libc_malloc(n);
  if (!p && n) allocation_finding("a failed allocation", n);
  return p;
}
void* calloc(size_t k, size_t n) {
  if (!armed.load(std::memory_order_relaxed)) return __libc_calloc(k, n);
  if (n && k > kMallocLimitBytes / n) allocation_finding("an allocation", k * n);
  void* p = __libc_calloc(k, n);
  if (!p && k && n) allocation_finding("a failed allocation", k * n);
  return p;
}
void* realloc(void* old, size_t n) {
  if (!armed.load(std::memory_order_relaxed)) return __libc_realloc(old, n);
  if (n > kMallocLimitBytes) allocation_finding("an allocation", n);
  void* p = __libc_realloc(old, n);
  if (!p && n) allocation_finding("a failed allocation", n);
  return p;
}
}
#endif

namespace {

namespace fs = std::filesystem;
using Target = int (*)(const uint8_t*, size_t);

struct Named {
  const char* name;
  Target target;
};
const Named kTargets[] = {{"store", lw::fuzz::fuzz_store},
                          {"codec", lw::fuzz::fuzz_codec},
                          {"image", lw::fuzz::fuzz_image},
                          {"contours", lw::fuzz::fuzz_contours},
                          {"curve", lw::fuzz::fuzz_curve}};

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename().string()[0] != '.') out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// Per input: every seed and fixed finding takes well under a second in a
// Release build; ASan is several times slower, and CI shares 2 cores.
constexpr int kSeconds = lw::test::kSanitized ? 60 : 20;
// Address space on top of what this process has mapped before it forks
// (libraries, gtest), and peak RSS: the corpus needs a few tens of MiB.
constexpr long long kHeadroomBytes = 1LL << 30;
constexpr long long kMaxRssKib = (lw::test::kSanitized ? 1536LL : 768LL) << 10;

long long mapped_bytes() {
  std::ifstream in("/proc/self/statm");
  long long pages = 0;
  in >> pages;
  return pages * sysconf(_SC_PAGESIZE);
}

// Replays the files of `folder` for every target, each in a child under the
// limits; returns how many.
int replay(const std::string& folder) {
  // One scratch folder for all the children (fuzz_input.cpp names it after
  // this process and removes it at exit; a child that crashes leaves nothing).
  lw::fuzz::write_input(nullptr, 0, "none");
  // Each child of the image target loads the OpenImageIO module itself (most
  // of a second): loading it here would start threads, and a child forked
  // from a process with threads may deadlock on a lock one of them held.
  int n = 0;
  for (const Named& t : kTargets) {
    for (const fs::path& f : files_in(fs::path(LENSWAVE_FUZZ_DIR) / t.name / folder)) {
      SCOPED_TRACE(f.string());
      std::ifstream in(f, std::ios::binary);
      const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      lw::test::ChildLimits limits;
      limits.seconds = kSeconds;
      if (!lw::test::kSanitized) limits.address_space_bytes = mapped_bytes() + kHeadroomBytes;
      const lw::test::ChildResult r = lw::test::run_in_child(
          [&] {
#if !LENSWAVE_TEST_SANITIZED && defined(__GLIBC__)
            mallopt(M_ARENA_MAX, 2);  // threads' 64 MiB arenas would eat the address space
            armed = true;
#endif
            return t.target(bytes.data(), bytes.size());
          },
          limits);
      EXPECT_TRUE(r.ok()) << r.describe();
      EXPECT_LE(r.max_rss_kib, kMaxRssKib) << r.describe();
      ++n;
    }
  }
  return n;
}

TEST(FuzzRegression, EveryCorpusFileReadsOrIsRefused) {
  // Each target has seeds; an empty corpus would make this test pass vacuously.
  for (const Named& t : kTargets)
    EXPECT_FALSE(files_in(fs::path(LENSWAVE_FUZZ_DIR) / t.name / "corpus").empty()) << t.name;
  EXPECT_GT(replay("corpus"), 0);
}

TEST(FuzzRegression, EveryFoundCrashStaysFixed) { replay("regressions"); }

TEST(FuzzRegression, DISABLED_PendingFindings) { replay("pending"); }

}  // namespace
