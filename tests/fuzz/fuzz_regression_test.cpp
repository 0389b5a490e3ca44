// Every file of every fuzz target's corpus/ and regressions/ folder through
// that target, in the ordinary builds (gcc Release, and ASan + UBSan): the
// seeds keep working and every crash the fuzzer found stays fixed.
// pending/ holds reproducers of findings not yet fixed; the DISABLED_ test
// replays them (--gtest_also_run_disabled_tests); a fixed one moves to
// regressions/.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tests/fuzz/fuzz_targets.h"

namespace {

namespace fs = std::filesystem;
using Target = int (*)(const uint8_t*, size_t);

struct Named {
  const char* name;
  Target target;
};
const Named kTargets[] = {{"store", lw::fuzz::fuzz_store},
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

// Replays the files of `folder` for every target; returns how many.
int replay(const std::string& folder) {
  int n = 0;
  for (const Named& t : kTargets) {
    for (const fs::path& f : files_in(fs::path(LENSWAVE_FUZZ_DIR) / t.name / folder)) {
      SCOPED_TRACE(f.string());
      std::ifstream in(f, std::ios::binary);
      const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      EXPECT_EQ(t.target(bytes.data(), bytes.size()), 0);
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
