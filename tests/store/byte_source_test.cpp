// Byte sources: a file and memory give the same bytes for any range, at the
// end and past it; vectored reads fill every range or refuse; one source
// serves many threads at once.
#include "store/byte_source.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <fstream>
#include <functional>
#include <memory>
#include <random>
#include <thread>

#include "common/io_error.h"
#include "tests/test_util.h"

namespace lw {
namespace {

std::vector<uint8_t> random_bytes(std::mt19937& rng, size_t n) {
  std::vector<uint8_t> b(n);
  for (uint8_t& v : b) v = static_cast<uint8_t>(rng());
  return b;
}

// The same bytes as a file and in memory.
std::vector<std::shared_ptr<const ByteSource>> both(const std::vector<uint8_t>& bytes, const std::string& path) {
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  return {open_byte_source(path), std::make_shared<MemoryByteSource>(bytes, "mem")};
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const IoError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ByteSource, AnyRangeReadsTheBytesThere) {
  const std::string dir = test::temp_dir("byte_source");
  std::mt19937 rng(7);
  for (size_t n : {0, 1, 7, 4096, 65537}) {
    const std::vector<uint8_t> bytes = random_bytes(rng, n);
    for (const auto& src : both(bytes, dir + "/f" + std::to_string(n))) {
      SCOPED_TRACE(src->name() + " of " + std::to_string(n) + " bytes");
      EXPECT_EQ(src->size(), n);
      for (int trial = 0; trial < 200; ++trial) {
        const uint64_t at = rng() % (n + 10);
        const size_t len = rng() % 5000;
        const std::vector<uint8_t> got = src->read_bytes(at, len);
        const size_t expect = at >= n ? 0 : std::min<size_t>(len, n - at);  // short only at the end
        ASSERT_EQ(got.size(), expect) << at << "+" << len;
        EXPECT_TRUE(std::equal(got.begin(), got.end(), bytes.begin() + std::min<uint64_t>(at, n)));
      }
    }
  }
}

TEST(ByteSource, VectoredReadsFillEveryRangeOrRefuse) {
  const std::string dir = test::temp_dir("byte_source_ranges");
  std::mt19937 rng(8);
  const std::vector<uint8_t> bytes = random_bytes(rng, 10000);
  for (const auto& src : both(bytes, dir + "/f")) {
    std::vector<std::vector<uint8_t>> bufs(20);
    std::vector<ByteRange> ranges;
    for (auto& b : bufs) {
      b.resize(rng() % 500);
      ranges.push_back({rng() % (bytes.size() - b.size()), b.size(), b.data()});
    }
    src->read_ranges(ranges);
    for (const ByteRange& r : ranges)
      EXPECT_EQ(0, std::memcmp(r.dst, bytes.data() + r.offset, r.size)) << src->name() << " at " << r.offset;
    std::vector<uint8_t> over(100);
    const std::string what = error_of([&] { src->read_ranges({{9950, over.size(), over.data()}}); });
    EXPECT_NE(what.find("truncated"), std::string::npos) << what;
    EXPECT_EQ(what.rfind(src->name(), 0), 0u) << what;
  }
}

TEST(ByteSource, OneSourceServesManyThreads) {
  const std::string dir = test::temp_dir("byte_source_threads");
  std::mt19937 rng(9);
  const std::vector<uint8_t> bytes = random_bytes(rng, 1 << 20);
  for (const auto& src : both(bytes, dir + "/f")) {
    std::atomic<int> wrong{0};
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
      threads.emplace_back([&, t] {
        std::mt19937 r(static_cast<unsigned>(t));
        for (int i = 0; i < 2000; ++i) {
          const uint64_t at = r() % bytes.size();
          const std::vector<uint8_t> got = src->read_bytes(at, 1 + r() % 3000);
          if (!std::equal(got.begin(), got.end(), bytes.begin() + at)) ++wrong;
        }
      });
    for (std::thread& t : threads) t.join();
    EXPECT_EQ(wrong, 0) << src->name();
  }
}

TEST(ByteSource, FilesThatCannotBeSourcesSaySo) {
  const std::string dir = test::temp_dir("byte_source_bad");
  const std::string missing = error_of([&] { open_byte_source(dir + "/missing"); });
  EXPECT_NE(missing.find("cannot open"), std::string::npos) << missing;
  EXPECT_EQ(missing.rfind(dir + "/missing", 0), 0u) << missing;
  const std::string folder = error_of([&] { open_byte_source(dir); });
  EXPECT_NE(folder.find("not a regular file"), std::string::npos) << folder;
}

}  // namespace
}  // namespace lw
