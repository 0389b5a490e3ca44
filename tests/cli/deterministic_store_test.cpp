// Deterministic stores (issue 20): the same input and options give the same
// bytes whatever the thread count (LENSWAVE_THREADS sizes every pool; --threads
// builds slices side by side), so that a store can be checked by its SHA-256
// and a distributed build merged into the file one machine would write.
// The real `lenswave build`, in children, compared byte for byte.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/test_util.h"

namespace lw {
namespace {

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Builds `input` into `out` with these options and LENSWAVE_THREADS=threads.
void build(const std::string& input, const std::string& out, int threads, const std::vector<std::string>& options) {
  std::vector<std::string> argv = {LENSWAVE_BIN, "build", input, "-o", out, "--quiet"};
  argv.insert(argv.end(), options.begin(), options.end());
  test::ChildLimits limits;
  limits.seconds = 120;
  const test::ChildResult r = test::run_program(argv, limits, {"LENSWAVE_THREADS=" + std::to_string(threads)});
  ASSERT_TRUE(r.ok()) << r.describe();
}

struct Case {
  const char* name;
  std::string input;
  const char* ext;
  std::vector<std::string> one, many;  // options of the two builds
};

TEST(DeterministicStore, SameInputSameBytesWhateverTheThreads) {
  const std::string dir = test::temp_dir("deterministic_store");
  const std::string samples = std::string(LENSWAVE_SOURCE_DIR) + "/samples";
  // Six slices of the phantom: enough for --threads 4 to build side by side.
  const std::string stack = dir + "/stack";
  std::filesystem::create_directory(stack);
  for (const char* slice : {"slice_000.png", "slice_006.png", "slice_012.png", "slice_018.png", "slice_024.png",
                            "slice_030.png"})
    std::filesystem::copy_file(samples + "/head_phantom/" + slice, stack + "/" + slice);
  const std::vector<Case> cases = {
      {"photograph, integer transform", samples + "/astronaut.png", "lws", {}, {}},
      {"photograph, float transform", samples + "/astronaut.png", "lws", {"--transform", "float"}, {"--transform", "float"}},
      {"slice stack, slices side by side", stack, "lws", {"--threads", "1"}, {"--threads", "4"}},
      // One OpenEXR part: tiles go out row by row as the build streams them.
      {"photograph, OpenEXR", samples + "/astronaut.png", "exr", {}, {}},
      // Several OpenEXR parts built side by side: each in its own file until
      // commit copies them in order (else their tiles interleave as they finish).
      {"slice stack, OpenEXR, slices side by side", stack, "exr", {"--threads", "1"}, {"--threads", "4"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string a = dir + "/one." + c.ext, b = dir + "/many." + c.ext;
    build(c.input, a, 1, c.one);
    build(c.input, b, 3, c.many);
    const std::string bytes = file_bytes(a);
    ASSERT_GT(bytes.size(), 1000u);
    EXPECT_TRUE(bytes == file_bytes(b)) << a << " and " << b << " differ";
  }
}

// A stack of more slices than the process may open files, to an OpenEXR
// store side by side: each part's own file goes into the store as soon as it
// and the parts before it are complete, so the open files are about the
// slices in flight (they were every slice's, two descriptors each, until
// commit: a 1000-slice stack failed under the usual limit of 1024).
TEST(DeterministicStore, OpenExrStackOfMoreSlicesThanOpenFiles) {
  const std::string dir = test::temp_dir("deterministic_store_many");
  const int w = 16, h = 16, slices = 300;
  std::string raw(static_cast<size_t>(w) * h * slices, '\0');
  for (size_t i = 0; i < raw.size(); ++i) raw[i] = static_cast<char>((i * 2654435761u) >> 24);
  std::ofstream(dir + "/vol.raw", std::ios::binary) << raw;
  const std::string shape = std::to_string(w) + "x" + std::to_string(h) + "x" + std::to_string(slices) + ":uint8";
  std::string first;
  for (const char* threads : {"1", "2"}) {
    const std::string out = dir + "/many" + threads + ".exr";
    test::ChildLimits limits;
    limits.seconds = 120;
    limits.open_files = 64;
    const test::ChildResult r = test::run_program(
        {LENSWAVE_BIN, "build", dir + "/vol.raw", "--raw", shape, "-o", out, "--threads", threads, "--quiet"}, limits);
    ASSERT_TRUE(r.ok()) << r.describe();
    if (first.empty()) {
      first = file_bytes(out);
    } else {
      EXPECT_TRUE(first == file_bytes(out)) << "--threads 1 and 2 differ";
    }
  }
  const test::ChildResult v = test::run_program({LENSWAVE_BIN, "verify", dir + "/vol.raw", "--raw", shape, dir + "/many2.exr"}, {});
  EXPECT_TRUE(v.ok()) << v.describe();
}

}  // namespace
}  // namespace lw
