#include "store/lws/container.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <random>
#include <thread>

#include "common/io_error.h"
#include "store/lws/tile_order.h"
#include "tests/store/counting_byte_source.h"
#include "tests/test_util.h"

namespace lw {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<uint8_t>;

// Whether the file starts with the container's magic (false when unreadable).
bool is_container_file(const std::string& path) {
  try {
    const auto source = open_byte_source(path);
    uint8_t head[8];
    return has_container_magic(head, source->read_at(0, sizeof head, head));
  } catch (const IoError&) {
    return false;
  }
}

// What a test container holds: layouts and, per part, blobs in index order.
struct Contents {
  std::vector<ContainerPartLayout> parts;
  std::vector<std::vector<Bytes>> blobs;
};

size_t blob_index(const ContainerPartLayout& l, int tx, int ty, int c) {
  return (static_cast<size_t>(ty) * l.tiles_x + tx) * l.channels + c;
}

std::string random_bytes(std::mt19937& rng, size_t n) {
  std::string s(n, '\0');
  for (char& ch : s) ch = static_cast<char>(rng() & 0xff);
  return s;
}

Contents random_contents(std::mt19937& rng, int max_parts = 4) {
  Contents c;
  const int parts = std::uniform_int_distribution<int>(1, max_parts)(rng);
  for (int p = 0; p < parts; ++p) {
    ContainerPartLayout l;
    l.tiles_x = std::uniform_int_distribution<int>(1, 5)(rng);
    l.tiles_y = std::uniform_int_distribution<int>(1, 5)(rng);
    l.channels = std::uniform_int_distribution<int>(1, 4)(rng);
    const int attributes = std::uniform_int_distribution<int>(0, 5)(rng);
    for (int a = 0; a < attributes; ++a)
      l.attributes[random_bytes(rng, rng() % 12)] = random_bytes(rng, rng() % 40);
    std::vector<Bytes> blobs(static_cast<size_t>(l.tiles_x) * l.tiles_y * l.channels);
    for (Bytes& b : blobs) {
      b.resize(rng() % 4 == 0 ? 0 : rng() % 2000);  // empty blobs are common: flat tiles
      for (uint8_t& v : b) v = static_cast<uint8_t>(rng());
    }
    c.parts.push_back(l);
    c.blobs.push_back(std::move(blobs));
  }
  return c;
}

// Puts every blob in a shuffled order from `threads` threads, then commits;
// rethrows the first error a thread met.
void write_contents(const std::string& path, const Contents& c, std::mt19937& rng, int threads = 4,
                    uint32_t version = kContainerVersion) {
  std::vector<std::array<int, 4>> order;  // part, tx, ty, channel
  for (size_t p = 0; p < c.parts.size(); ++p)
    for (int ty = 0; ty < c.parts[p].tiles_y; ++ty)
      for (int tx = 0; tx < c.parts[p].tiles_x; ++tx)
        for (int ch = 0; ch < c.parts[p].channels; ++ch) order.push_back({static_cast<int>(p), tx, ty, ch});
  std::shuffle(order.begin(), order.end(), rng);
  ContainerWriter w(path, c.parts, version);
  std::atomic<size_t> next{0};
  std::mutex mu;
  std::exception_ptr error;
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&] {
      try {
        for (size_t i; (i = next++) < order.size();) {
          const auto [p, tx, ty, ch] = order[i];
          const Bytes& b = c.blobs[p][blob_index(c.parts[p], tx, ty, ch)];
          w.put(p, tx, ty, ch, b.data(), b.size());
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
      }
    });
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  w.commit();
}

// Reads everything back (from several threads) and compares.
void expect_contents(const std::string& path, const Contents& c) {
  ContainerReader r(open_byte_source(path));
  ASSERT_EQ(r.parts(), static_cast<int>(c.parts.size()));
  for (int p = 0; p < r.parts(); ++p) {
    EXPECT_EQ(r.attributes(p), c.parts[p].attributes);
    ASSERT_EQ(r.tiles_x(p), c.parts[p].tiles_x);
    ASSERT_EQ(r.tiles_y(p), c.parts[p].tiles_y);
    ASSERT_EQ(r.channels(p), c.parts[p].channels);
  }
  std::atomic<int> mismatches{0};
  std::vector<std::thread> pool;
  for (int t = 0; t < 4; ++t)
    pool.emplace_back([&, t] {
      Bytes got;
      for (int p = 0; p < r.parts(); ++p) {
        const ContainerPartLayout& l = c.parts[p];
        for (int ty = 0; ty < l.tiles_y; ++ty)
          for (int tx = (ty + t) % 4; tx < l.tiles_x; tx += 4)  // each thread a quarter of the tiles
            for (int ch = 0; ch < l.channels; ++ch) {
              const Bytes& want = c.blobs[p][blob_index(l, tx, ty, ch)];
              r.read_blob(p, tx, ty, ch, &got);
              if (got != want || r.blob_size(p, tx, ty, ch) != want.size()) ++mismatches;
            }
      }
    });
  for (std::thread& t : pool) t.join();
  EXPECT_EQ(mismatches, 0);
}

bool has_temporaries(const std::string& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().string().find(".tmp-") != std::string::npos) return true;
  return false;
}

Bytes read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), {});
}

void write_file(const std::string& path, const Bytes& b) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

// Runs f, which must throw an IoError of one line naming `path`; returns what().
std::string io_error_of(const std::string& path, const std::function<void()>& f) {
  try {
    f();
  } catch (const IoError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_EQ(what.rfind(path + ": ", 0), 0u) << what;
    return what;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an IoError: " << e.what();
    return "";
  }
  ADD_FAILURE() << "no error";
  return "";
}

// Opens and reads every blob; the first error's message, or "" when all is well.
std::string open_and_read_all(const std::string& path) {
  try {
    ContainerReader r(open_byte_source(path));
    Bytes b;
    for (int p = 0; p < r.parts(); ++p)
      for (int ty = 0; ty < r.tiles_y(p); ++ty)
        for (int tx = 0; tx < r.tiles_x(p); ++tx)
          for (int c = 0; c < r.channels(p); ++c) r.read_blob(p, tx, ty, c, &b);
  } catch (const IoError& e) {
    return e.what();
  }
  return "";
}

uint32_t load_u32(const Bytes& b, size_t at) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(b[at + i]) << (8 * i);
  return v;
}
uint64_t load_u64(const Bytes& b, size_t at) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(b[at + i]) << (8 * i);
  return v;
}
void store_u32(Bytes& b, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = static_cast<uint8_t>(v >> (8 * i));
}
void store_u64(Bytes& b, size_t at, uint64_t v) {
  for (int i = 0; i < 8; ++i) b[at + i] = static_cast<uint8_t>(v >> (8 * i));
}

// The file with its index replaced by edit(index), and the trailer (offset,
// size, checksum) made to match, so that only the index's own checks remain.
Bytes with_edited_index(const Bytes& file, const std::function<void(Bytes&)>& edit) {
  const size_t trailer = file.size() - 32;
  const uint64_t offset = load_u64(file, trailer), size = load_u64(file, trailer + 8);
  Bytes index(file.begin() + static_cast<std::ptrdiff_t>(offset),
              file.begin() + static_cast<std::ptrdiff_t>(offset + size));
  edit(index);
  Bytes out(file.begin(), file.begin() + static_cast<std::ptrdiff_t>(offset));
  out.insert(out.end(), index.begin(), index.end());
  out.insert(out.end(), file.begin() + static_cast<std::ptrdiff_t>(trailer), file.end());
  const size_t t = out.size() - 32;
  store_u64(out, t + 8, index.size());
  store_u32(out, t + 16, static_cast<uint32_t>(crc32(0, index.data(), static_cast<uInt>(index.size()))));
  return out;
}

// Where part 0's grid (u32 tiles_x) starts in an index.
size_t part0_grid(const Bytes& index) {
  size_t at = 8;  // part count, attribute count
  for (uint32_t a = load_u32(index, 4); a > 0; --a) {
    at += 4 + load_u32(index, at);
    at += 4 + load_u32(index, at);
  }
  return at;
}

class ContainerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::temp_dir("container");
    // A small fixed container for the damage tests.
    fixed_.parts = {ContainerPartLayout{{{"a", "1"}, {"b", std::string("x\0y", 3)}}, 2, 1, 3},
                    ContainerPartLayout{{}, 1, 2, 1}};
    fixed_.blobs = {{Bytes{1, 2, 3}, Bytes{}, Bytes(40, 7), Bytes{9}, Bytes(17, 1), Bytes{5, 5}},
                    {Bytes(10, 3), Bytes(3, 4)}};
    std::mt19937 rng(1);
    write_contents(fixed_path(), fixed_, rng);
    write_contents(fixed2_path(), fixed_, rng, 4, 2);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file(const std::string& name) const { return dir_ + "/" + name; }
  std::string fixed_path() const { return file("fixed.lws"); }    // format 3
  std::string fixed2_path() const { return file("fixed2.lws"); }  // format 2
  // Where format 3's blobs end and its index pages begin.
  uint64_t fixed_pages_offset() const {
    uint64_t end = 16;
    for (const auto& part : fixed_.blobs)
      for (const Bytes& b : part) end += b.size();
    return end;
  }

  std::string dir_;
  Contents fixed_;
};

TEST_F(ContainerTest, RoundTripsRandomLayoutsPutInAnyOrderFromSeveralThreads) {
  for (unsigned seed = 0; seed < 25; ++seed) {
    SCOPED_TRACE(seed);
    std::mt19937 rng(seed);
    const Contents c = random_contents(rng);
    const std::string path = file("random.lws");
    for (uint32_t version : {2u, 3u}) {
      write_contents(path, c, rng, 4, version);
      expect_contents(path, c);
      EXPECT_TRUE(is_container_file(path));
      EXPECT_EQ(ContainerReader(open_byte_source(path)).version(), version);
    }
  }
  EXPECT_FALSE(has_temporaries(dir_));
}

TEST_F(ContainerTest, AttributesKeepArbitraryBytes) {
  Contents c;
  ContainerPartLayout l;
  l.attributes[std::string("\0", 1)] = std::string("\0\0\xff\n", 4);
  l.attributes[""] = "";
  l.attributes["lenswave.filter"] = "short-quadratic";
  l.attributes[std::string(300, '\xfe')] = std::string(100000, '\0');
  c.parts = {l};
  c.blobs = {{Bytes(3000000, 0x5a)}};  // and one large blob
  std::mt19937 rng(2);
  write_contents(file("attrs.lws"), c, rng, 1);
  expect_contents(file("attrs.lws"), c);
}

TEST_F(ContainerTest, ContainerWithoutPartsRoundTrips) {
  { ContainerWriter(file("empty.lws"), {}).commit(); }
  ContainerReader r(open_byte_source(file("empty.lws")));
  EXPECT_EQ(r.parts(), 0);
}

TEST_F(ContainerTest, CopiesBlobsBetweenContainersWithoutDecoding) {
  std::mt19937 rng(3);
  Contents a = random_contents(rng, 3);
  write_contents(file("a.lws"), a, rng);
  ContainerReader source(open_byte_source(file("a.lws")));

  // b: a's parts reversed (whole-part copies), then part 0 transposed blob by blob.
  Contents b;
  for (size_t p = a.parts.size(); p-- > 0;) {
    b.parts.push_back(a.parts[p]);
    b.parts.back().attributes["copied"] = "yes";
    b.blobs.push_back(a.blobs[p]);
  }
  const ContainerPartLayout& l0 = a.parts[0];
  ContainerPartLayout transposed{{}, l0.tiles_y, l0.tiles_x, l0.channels};
  b.parts.push_back(transposed);
  b.blobs.emplace_back(a.blobs[0].size());
  {
    ContainerWriter w(file("b.lws"), b.parts);
    const int n = static_cast<int>(a.parts.size());
    for (int p = 0; p < n; ++p) w.put_part_copy(n - 1 - p, source, p);
    for (int ty = 0; ty < l0.tiles_y; ++ty)
      for (int tx = 0; tx < l0.tiles_x; ++tx)
        for (int c = 0; c < l0.channels; ++c) {
          w.put_copy(n, ty, tx, c, source, 0, tx, ty, c);
          b.blobs[n][blob_index(transposed, ty, tx, c)] = a.blobs[0][blob_index(l0, tx, ty, c)];
        }
    w.commit();
  }
  expect_contents(file("b.lws"), b);
}

// A FileByteSource that counts the bytes read through it.
class CountingFileSource : public FileByteSource {
 public:
  using FileByteSource::FileByteSource;
  size_t read_at(uint64_t offset, size_t n, void* dst) const override {
    bytes += n;
    return FileByteSource::read_at(offset, n, dst);
  }
  mutable std::atomic<uint64_t> bytes{0};
};

// Blobs copied from a local file are copied by reference: commit() copies
// the bytes in the kernel (copy_file_range), nothing reads them; from any
// other source they are read. Either way the same file, over random
// layouts, whole parts and single blobs in shuffled order.
TEST_F(ContainerTest, CopiesFromALocalFileReadOnlyItsIndex) {
  std::mt19937 rng(17);
  for (int round = 0; round < 6; ++round) {
    SCOPED_TRACE(round);
    const Contents a = random_contents(rng, 3);
    write_contents(file("src.lws"), a, rng);
    uint64_t blob_bytes = 0;
    for (const auto& part : a.blobs)
      for (const Bytes& b : part) blob_bytes += b.size();
    const auto counting = std::make_shared<CountingFileSource>(file("src.lws"));
    const Bytes whole = read_file(file("src.lws"));
    const auto copy_into = [&](const std::string& out, const std::shared_ptr<const ByteSource>& from) {
      ContainerReader source(from);
      counting->bytes = 0;  // from here: the index pages only (by reference)
      ContainerWriter w(out, a.parts);
      const int n = static_cast<int>(a.parts.size());
      for (int p = 1; p < n; ++p) w.put_part_copy(p, source, p);
      const ContainerPartLayout& l0 = a.parts[0];
      std::vector<std::array<int, 3>> blobs;
      for (int ty = 0; ty < l0.tiles_y; ++ty)
        for (int tx = 0; tx < l0.tiles_x; ++tx)
          for (int c = 0; c < l0.channels; ++c) blobs.push_back({tx, ty, c});
      std::shuffle(blobs.begin(), blobs.end(), rng);
      for (const auto& [tx, ty, c] : blobs) w.put_copy(0, tx, ty, c, source, 0, tx, ty, c);
      w.commit();
    };
    copy_into(file("by_reference.lws"), counting);
    const uint64_t read_by_reference = counting->bytes;
    copy_into(file("by_reading.lws"), std::make_shared<MemoryByteSource>(whole, "src in memory"));
    EXPECT_TRUE(read_file(file("by_reference.lws")) == whole);
    EXPECT_TRUE(read_file(file("by_reading.lws")) == whole);
    // The index pages (8 bytes a blob), never the blobs.
    ASSERT_GT(blob_bytes, 0u);
    EXPECT_LT(read_by_reference, whole.size() - blob_bytes) << blob_bytes << " blob bytes";
  }
}

TEST_F(ContainerTest, CopyOfAMismatchedPartIsRefused) {
  ContainerReader source(open_byte_source(fixed_path()));
  ContainerWriter w(file("bad_copy.lws"), {ContainerPartLayout{{}, 3, 1, 3}});
  io_error_of(file("bad_copy.lws"), [&] { w.put_part_copy(0, source, 0); });
}

TEST_F(ContainerTest, EveryTruncationIsAnErrorNotACrash) {
  for (const std::string& fixed : {fixed_path(), fixed2_path()}) {
    const Bytes whole = read_file(fixed);
    const std::string path = file("truncated.lws");
    for (size_t n = 0; n < whole.size(); ++n) {
      SCOPED_TRACE(fixed + " " + std::to_string(n));
      write_file(path, Bytes(whole.begin(), whole.begin() + static_cast<std::ptrdiff_t>(n)));
      io_error_of(path, [&] { ContainerReader r(open_byte_source(path)); });
    }
  }
}

TEST_F(ContainerTest, EveryFlippedByteOfFormat2IsCaughtOnOpenOrOnRead) {
  const Bytes whole = read_file(fixed2_path());
  const uint64_t index_offset = load_u64(whole, whole.size() - 32);
  const std::string path = file("flipped.lws");
  for (size_t at = 0; at < whole.size(); ++at)
    for (uint8_t mask : {0x01, 0x80, 0xff}) {
      SCOPED_TRACE(std::to_string(at) + " ^ " + std::to_string(mask));
      Bytes b = whole;
      b[at] ^= mask;
      write_file(path, b);
      // The header's reserved field is ignored; the trailer's is format 3's
      // version now, so a flip there is an error (below).
      const bool reserved = at >= 12 && at < 16;
      if (reserved) {
        EXPECT_EQ(open_and_read_all(path), "");  // written 0, ignored on read
      } else if (at >= 16 && at < index_offset) {
        // Blob bytes: the index is fine, the blob's checksum is not.
        const std::string what = open_and_read_all(path);
        EXPECT_NE(what.find("is corrupt (checksum)"), std::string::npos) << what;
      } else {
        io_error_of(path, [&] { ContainerReader r(open_byte_source(path)); });
      }
    }
}

// Format 3 never reads its first 16 bytes (it opens from the end); every
// other byte is checked on open (root, trailer) or on first use (a page, a blob).
TEST_F(ContainerTest, EveryFlippedByteIsCaughtOnOpenOrOnRead) {
  const Bytes whole = read_file(fixed_path());
  const uint64_t root_offset = load_u64(whole, whole.size() - 32), pages_offset = fixed_pages_offset();
  const std::string path = file("flipped.lws");
  for (size_t at = 0; at < whole.size(); ++at)
    for (uint8_t mask : {0x01, 0x80, 0xff}) {
      SCOPED_TRACE(std::to_string(at) + " ^ " + std::to_string(mask));
      Bytes b = whole;
      b[at] ^= mask;
      write_file(path, b);
      if (at < 16) {
        EXPECT_EQ(open_and_read_all(path), "");
      } else if (at < pages_offset) {
        const std::string what = open_and_read_all(path);
        EXPECT_NE(what.find("is corrupt (checksum)"), std::string::npos) << what;
      } else if (at < root_offset) {
        const std::string what = open_and_read_all(path);
        EXPECT_NE(what.find("damaged index page"), std::string::npos) << what;
      } else {
        io_error_of(path, [&] { ContainerReader r(open_byte_source(path)); });
      }
    }
}

TEST_F(ContainerTest, CorruptBlobNamesTheTile) {
  Bytes b = read_file(fixed_path());
  ContainerReader good(open_byte_source(fixed_path()));
  // Find the blob of tile 1,0 channel 1 of part 0 (17 bytes of 1) and damage it.
  Bytes want;
  good.read_blob(0, 1, 0, 1, &want);
  const auto it = std::search(b.begin(), b.end(), want.begin(), want.end());
  ASSERT_NE(it, b.end());
  *(it + 5) ^= 0x10;
  write_file(file("bad_blob.lws"), b);
  ContainerReader r(open_byte_source(file("bad_blob.lws")));
  Bytes got;
  r.read_blob(0, 0, 0, 0, &got);  // the others still read
  EXPECT_EQ(got, (Bytes{1, 2, 3}));
  const std::string what = io_error_of(file("bad_blob.lws"), [&] { r.read_blob(0, 1, 0, 1, &got); });
  EXPECT_NE(what.find("tile 1,0 channel 1 of part 0 is corrupt (checksum)"), std::string::npos) << what;
}

TEST_F(ContainerTest, DamagedFormat2IndexWithAValidChecksumIsStillRefused) {
  const Bytes whole = read_file(fixed2_path());
  const std::string path = file("crafted.lws");
  const uint64_t index_offset = load_u64(whole, whole.size() - 32);
  struct Case {
    const char* name;
    std::function<void(Bytes&)> edit;
    const char* expect;
  };
  const std::vector<Case> cases = {
      {"huge part count", [](Bytes& i) { store_u32(i, 0, 0xffffffff); }, "part count"},
      {"extra part", [](Bytes& i) { store_u32(i, 0, 3); }, "runs past the end"},
      {"no parts", [](Bytes& i) { store_u32(i, 0, 0); }, "bytes after the last part"},
      {"huge attribute count", [](Bytes& i) { store_u32(i, 4, 0xffffffff); }, "attribute count"},
      {"huge key length", [](Bytes& i) { store_u32(i, 8, 0xffffffff); }, "attribute key"},
      {"duplicate key", [](Bytes& i) { i[4 + 4 + 4 + 1 + 4 + 1 + 4] = 'a'; }, "duplicate attribute"},
      {"huge grid",
       [](Bytes& i) {
         const size_t g = part0_grid(i);
         for (int k = 0; k < 3; ++k) store_u32(i, g + 4 * k, 0x7fffffff);
       },
       "more tiles than the index holds"},
      {"grid over INT_MAX", [](Bytes& i) { store_u32(i, part0_grid(i), 0x80000000u); }, "grid"},
      {"empty grid", [](Bytes& i) { store_u32(i, part0_grid(i) + 4, 0); }, "grid"},
      {"no channels", [](Bytes& i) { store_u32(i, part0_grid(i) + 8, 0); }, "grid"},
      {"offset past the end", [](Bytes& i) { store_u64(i, part0_grid(i) + 12, 1ull << 40); }, "outside the file"},
      {"offset in the header", [](Bytes& i) { store_u64(i, part0_grid(i) + 12, 3); }, "outside the file"},
      {"offset at the index",
       [&](Bytes& i) { store_u64(i, part0_grid(i) + 12, index_offset); },
       "outside the file"},
      {"size into the index", [](Bytes& i) { store_u64(i, part0_grid(i) + 20, 1ull << 20); }, "outside the file"},
      {"size wraps around",
       [](Bytes& i) {
         store_u64(i, part0_grid(i) + 12, 16);
         store_u64(i, part0_grid(i) + 20, ~0ull);
       },
       "outside the file"},
      {"trailing bytes", [](Bytes& i) { i.push_back(0); }, "bytes after the last part"},
      {"short by one", [](Bytes& i) { i.pop_back(); }, "part 1 has more tiles than the index holds"},
      {"empty index", [](Bytes& i) { i.clear(); }, "runs past the end"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    write_file(path, with_edited_index(whole, c.edit));
    const std::string what = io_error_of(path, [&] { ContainerReader r(open_byte_source(path)); });
    EXPECT_NE(what.find(c.expect), std::string::npos) << what;
  }
}

TEST_F(ContainerTest, DamagedFormat2TrailerAndHeaderAreRefused) {
  const Bytes whole = read_file(fixed2_path());
  const size_t t = whole.size() - 32;
  const std::string path = file("trailer.lws");
  struct Case {
    const char* name;
    std::function<void(Bytes&)> edit;
    const char* expect;
  };
  const std::vector<Case> cases = {
      {"index offset 0", [&](Bytes& b) { store_u64(b, t, 0); }, "damaged trailer"},
      {"index in the header", [&](Bytes& b) { store_u64(b, t, 15); }, "damaged trailer"},
      {"index offset huge", [&](Bytes& b) { store_u64(b, t, ~0ull); }, "damaged trailer"},
      {"index size huge", [&](Bytes& b) { store_u64(b, t + 8, ~0ull); }, "damaged trailer"},
      {"index size off by one", [&](Bytes& b) { store_u64(b, t + 8, load_u64(b, t + 8) + 1); }, "damaged trailer"},
      {"index checksum", [&](Bytes& b) { b[t + 16] ^= 1; }, "damaged index (checksum)"},
      {"end marker", [&](Bytes& b) { b[t + 24] = 'X'; }, "no end marker"},
      {"magic", [](Bytes& b) { b[0] = 'X'; }, "not a Lenswave store"},
      {"newer version", [](Bytes& b) { store_u32(b, 8, 4); },
       "made by a newer Lenswave (store format 4; this one reads up to 3)"},
      {"format 3 head, format 2 trailer", [](Bytes& b) { store_u32(b, 8, 3); }, "damaged trailer"},
      {"much newer version", [](Bytes& b) { store_u32(b, 8, 0xffffffff); }, "store format 4294967295;"},
      {"older version", [](Bytes& b) { store_u32(b, 8, 1); }, "unknown store format 1"},
      {"appended bytes", [](Bytes& b) { b.push_back(0); }, "no end marker"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    Bytes b = whole;
    c.edit(b);
    write_file(path, b);
    const std::string what = io_error_of(path, [&] { ContainerReader r(open_byte_source(path)); });
    EXPECT_NE(what.find(c.expect), std::string::npos) << what;
  }
}

// Format 3's root directory, edited with its checksum made to match: the
// offsets of blobs, pages and root must still follow each other.
TEST_F(ContainerTest, DamagedRootWithAValidChecksumIsStillRefused) {
  const Bytes whole = read_file(fixed_path());
  const std::string path = file("crafted.lws");
  // Part 0: 2 attributes, grid at part0_grid, then page_tiles and one page
  // reference (data offset, data size, page offset, crc).
  struct Case {
    const char* name;
    std::function<void(Bytes&)> edit;
    const char* expect;
  };
  const std::vector<Case> cases = {
      {"huge part count", [](Bytes& i) { store_u32(i, 0, 0xffffffff); }, "part count"},
      {"extra part", [](Bytes& i) { store_u32(i, 0, 3); }, "part count 3"},
      {"no parts", [](Bytes& i) { store_u32(i, 0, 0); }, "bytes after the last part"},
      {"huge attribute count", [](Bytes& i) { store_u32(i, 4, 0xffffffff); }, "attribute count"},
      {"huge grid", [](Bytes& i) { store_u32(i, part0_grid(i), 0x7fffffff); }, "grid"},
      {"empty grid", [](Bytes& i) { store_u32(i, part0_grid(i) + 4, 0); }, "grid"},
      {"more pages than written", [](Bytes& i) { store_u32(i, part0_grid(i) + 12, 1); }, "damaged index"},
      {"pages of no tiles", [](Bytes& i) { store_u32(i, part0_grid(i) + 12, 0); }, "pages of 0 tiles"},
      {"data offset moved", [](Bytes& i) { store_u64(i, part0_grid(i) + 16, 17); }, "lie outside the file"},
      {"data size huge", [](Bytes& i) { store_u64(i, part0_grid(i) + 24, ~0ull); }, "lie outside the file"},
      {"data size short", [](Bytes& i) { store_u64(i, part0_grid(i) + 24, load_u64(i, part0_grid(i) + 24) - 1); },
       "lie outside the file"},
      {"page offset moved", [](Bytes& i) { store_u64(i, part0_grid(i) + 32, load_u64(i, part0_grid(i) + 32) + 8); },
       "lies outside the file"},
      {"trailing bytes", [](Bytes& i) { i.push_back(0); }, "bytes after the last part"},
      {"empty root", [](Bytes& i) { i.clear(); }, "runs past the end"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    write_file(path, with_edited_index(whole, c.edit));
    const std::string what = io_error_of(path, [&] { ContainerReader r(open_byte_source(path)); });
    EXPECT_NE(what.find(c.expect), std::string::npos) << what;
  }
}

// A page whose checksum matches but whose sizes do not add up to its data.
TEST_F(ContainerTest, DamagedPageWithAValidChecksumIsRefusedOnUse) {
  Bytes whole = read_file(fixed_path());
  const std::string path = file("page.lws");
  const uint64_t root = load_u64(whole, whole.size() - 32);
  Bytes index(whole.begin() + static_cast<std::ptrdiff_t>(root), whole.end() - 32);
  const size_t ref = part0_grid(index) + 16;
  const uint64_t page = load_u64(index, ref + 16);
  store_u32(whole, page, load_u32(whole, page) + 1);  // blob 0's size
  store_u32(index, ref + 24, static_cast<uint32_t>(crc32(0, whole.data() + page, 6 * 8)));
  write_file(path, with_edited_index(whole, [&](Bytes& i) { i = index; }));
  ContainerReader r(open_byte_source(path));
  Bytes b;
  const std::string what = io_error_of(path, [&] { r.read_blob(0, 0, 0, 0, &b); });
  EXPECT_NE(what.find("damaged index page 0 of part 0 (its tiles overrun their data)"), std::string::npos) << what;
  r.read_blob(1, 0, 1, 0, &b);  // another part's page is fine
  EXPECT_EQ(b, fixed_.blobs[1][1]);
}

TEST_F(ContainerTest, DamagedFormat3TrailerIsRefused) {
  const Bytes whole = read_file(fixed_path());
  const size_t t = whole.size() - 32;
  const std::string path = file("trailer.lws");
  struct Case {
    const char* name;
    std::function<void(Bytes&)> edit;
    const char* expect;
  };
  const std::vector<Case> cases = {
      {"root offset 0", [&](Bytes& b) { store_u64(b, t, 0); }, "damaged trailer"},
      {"root size off by one", [&](Bytes& b) { store_u64(b, t + 8, load_u64(b, t + 8) + 1); }, "damaged trailer"},
      {"root checksum", [&](Bytes& b) { b[t + 16] ^= 1; }, "damaged index (checksum)"},
      {"newer version", [&](Bytes& b) { store_u32(b, t + 20, 4); },
       "made by a newer Lenswave (store format 4; this one reads up to 3)"},
      {"version 1", [&](Bytes& b) { store_u32(b, t + 20, 1); }, "damaged trailer (store format 1)"},
      {"version 0 (format 2's)", [&](Bytes& b) { store_u32(b, t + 20, 0); }, "damaged trailer (store format 0"},
      {"end marker", [&](Bytes& b) { b[t + 24] = 'X'; }, "no end marker"},
      {"appended bytes", [](Bytes& b) { b.push_back(0); }, "no end marker"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    Bytes b = whole;
    c.edit(b);
    write_file(path, b);
    const std::string what = io_error_of(path, [&] { ContainerReader r(open_byte_source(path)); });
    EXPECT_NE(what.find(c.expect), std::string::npos) << what;
  }
}

// Property: whatever the order and threads of the puts, the blobs lie in
// the file in Morton order of their tiles, a tile's channels together, back
// to back from byte 16; and the file's bytes are the same.
TEST_F(ContainerTest, BlobsLieInMortonOrderAndTheBytesDoNotDependOnThePuts) {
  for (unsigned seed = 0; seed < 20; ++seed) {
    SCOPED_TRACE(seed);
    std::mt19937 rng(100 + seed);
    Contents c = random_contents(rng, 3);
    c.parts[0].tiles_x = std::uniform_int_distribution<int>(1, 40)(rng);  // bigger grids too
    c.parts[0].tiles_y = std::uniform_int_distribution<int>(1, 40)(rng);
    c.blobs[0].assign(static_cast<size_t>(c.parts[0].tiles_x) * c.parts[0].tiles_y * c.parts[0].channels, Bytes{});
    for (Bytes& b : c.blobs[0]) b.assign(rng() % 50, static_cast<uint8_t>(rng()));
    write_contents(file("one.lws"), c, rng, 1);
    write_contents(file("four.lws"), c, rng, 4);
    EXPECT_EQ(read_file(file("one.lws")), read_file(file("four.lws")));
    ContainerReader r(open_byte_source(file("four.lws")));
    uint64_t at = 16;
    for (int p = 0; p < r.parts(); ++p)
      for_each_tile_in_morton_order(r.tiles_x(p), r.tiles_y(p), [&](uint32_t tx, uint32_t ty) {
        for (int ch = 0; ch < r.channels(p); ++ch) {
          ASSERT_EQ(r.blob_offset(p, tx, ty, ch), at);
          at += r.blob_size(p, tx, ty, ch);
        }
      });
    expect_contents(file("four.lws"), c);
  }
}

// A 10^6-tile part opens from one read of its last kilobytes; a tile's
// entry then costs one index page; a batch over several pages reads them
// in one vectored read.
TEST_F(ContainerTest, OpeningAMillionTilePartReadsOnlyTheTail) {
  const std::string path = file("big.lws");
  const int side = 1000;
  {
    ContainerWriter w(path, {ContainerPartLayout{{{"k", "v"}}, side, side, 1}});
    for (int ty = 0; ty < side; ++ty)
      for (int tx = 0; tx < side; ++tx) {
        const uint8_t byte = static_cast<uint8_t>(tx ^ ty);
        // Mostly empty blobs keep the file small; every 97th has a byte.
        w.put(0, tx, ty, 0, &byte, (tx + ty * side) % 97 == 0 ? 1 : 0);
      }
    w.commit();
  }
  const auto counting = std::make_shared<test::CountingByteSource>(open_byte_source(path));
  const uint64_t size = counting->size();
  ContainerReader r(counting);
  EXPECT_EQ(counting->ranges(), 1u);
  EXPECT_LE(counting->bytes(), 16u << 10);
  EXPECT_GE(counting->lowest(), size - (16u << 10));
  EXPECT_EQ(r.tiles_x(0), side);
  EXPECT_EQ(r.attributes(0).at("k"), "v");

  counting->reset();
  Bytes b;
  r.read_blob(0, 0, 97, 0, &b);  // rank 97 * ... : some page
  EXPECT_EQ(b, Bytes{static_cast<uint8_t>(97)});
  EXPECT_EQ(counting->ranges(), 2u);  // its page (4096 entries of 8 bytes) and the blob
  EXPECT_LE(counting->bytes(), 4096u * 8 + 1);

  // Tiles far apart: several pages, one vectored read for all of them.
  counting->reset();
  std::vector<ContainerReader::BlobKey> keys = {{0, 999, 999, 0}, {0, 500, 0, 0}, {0, 0, 500, 0}, {0, 999, 0, 0}};
  r.fetch_index(keys);
  EXPECT_EQ(counting->vectored(), 1);
  EXPECT_EQ(counting->ranges(), 4u);
  counting->reset();
  std::vector<Bytes> blobs;
  r.read_blobs(keys, &blobs);  // pages already read: only the blobs
  EXPECT_EQ(counting->vectored(), 1);
  EXPECT_EQ(blobs[3], (999 % 97 == 0) ? Bytes{static_cast<uint8_t>(999)} : Bytes{});
}

TEST_F(ContainerTest, NotAContainer) {
  write_file(file("text.lws"), Bytes{'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd'});
  write_file(file("exr.exr"), Bytes{0x76, 0x2f, 0x31, 0x01, 2, 0, 0, 0, 0, 0});
  write_file(file("short.lws"), Bytes{'L', 'W'});
  for (const char* name : {"text.lws", "exr.exr", "short.lws"}) {
    EXPECT_FALSE(is_container_file(file(name))) << name;
    io_error_of(file(name), [&] { ContainerReader r(open_byte_source(file(name))); });
  }
  EXPECT_FALSE(is_container_file(file("missing.lws")));
  EXPECT_FALSE(is_container_file(dir_));
  io_error_of(file("missing.lws"), [&] { ContainerReader r(open_byte_source(file("missing.lws"))); });
  io_error_of(dir_, [&] { ContainerReader r(open_byte_source(dir_)); });
  EXPECT_TRUE(is_container_file(fixed_path()));
}

TEST_F(ContainerTest, QueriesOutsideTheFileAreErrors) {
  ContainerReader r(open_byte_source(fixed_path()));
  Bytes b;
  const std::string p = fixed_path();
  io_error_of(p, [&] { r.attributes(2); });
  io_error_of(p, [&] { r.tiles_x(-1); });
  io_error_of(p, [&] { r.blob_size(0, 2, 0, 0); });
  io_error_of(p, [&] { r.read_blob(0, 0, 1, 0, &b); });
  io_error_of(p, [&] { r.read_blob(0, 0, 0, 3, &b); });
  io_error_of(p, [&] { r.read_blob(1, 0, 0, -1, &b); });
}

TEST_F(ContainerTest, MissingBlobsAtCommitLeaveNoFile) {
  const std::string path = file("missing_blobs.lws");
  {
    ContainerWriter w(path, {ContainerPartLayout{{}, 2, 2, 1}});
    const uint8_t byte = 1;
    w.put(0, 0, 0, 0, &byte, 1);
    w.put(0, 1, 1, 0, &byte, 1);
    const std::string what = io_error_of(path, [&] { w.commit(); });
    EXPECT_NE(what.find("2 of 4 tiles were never written (first: tile 1,0 channel 0 of part 0)"), std::string::npos)
        << what;
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(has_temporaries(dir_));
}

TEST_F(ContainerTest, WriterWithoutCommitLeavesNoFile) {
  {
    ContainerWriter w(file("abandoned.lws"), {ContainerPartLayout{}});
    const uint8_t byte = 1;
    w.put(0, 0, 0, 0, &byte, 1);
  }
  EXPECT_FALSE(fs::exists(file("abandoned.lws")));
  EXPECT_FALSE(has_temporaries(dir_));
}

TEST_F(ContainerTest, MisuseOfTheWriterIsAnError) {
  const std::string path = file("misuse.lws");
  io_error_of(path, [&] { ContainerWriter w(path, {ContainerPartLayout{{}, 0, 1, 1}}); });
  io_error_of(path, [&] { ContainerWriter w(path, {ContainerPartLayout{{}, 1, 1, 0}}); });
  io_error_of(path, [&] { ContainerWriter w(path, {ContainerPartLayout{{}, 1 << 16, 1 << 16, 1}}); });
  ContainerWriter w(path, {ContainerPartLayout{{}, 2, 1, 1}});
  const uint8_t byte = 1;
  io_error_of(path, [&] { w.put(1, 0, 0, 0, &byte, 1); });
  io_error_of(path, [&] { w.put(0, 2, 0, 0, &byte, 1); });
  io_error_of(path, [&] { w.put(0, 0, -1, 0, &byte, 1); });
  w.put(0, 0, 0, 0, &byte, 1);
  EXPECT_NE(io_error_of(path, [&] { w.put(0, 0, 0, 0, &byte, 1); }).find("put twice"), std::string::npos);
  w.put(0, 1, 0, 0, nullptr, 0);
  w.commit();
  io_error_of(path, [&] { w.put(0, 1, 0, 0, &byte, 1); });
  io_error_of(path, [&] { w.commit(); });
  EXPECT_EQ(ContainerReader(open_byte_source(path)).blob_size(0, 0, 0, 0), 1u);
}

TEST_F(ContainerTest, UnwritablePathIsAnError) {
  write_file(file("plain_file"), Bytes{1});
  for (const std::string& path : {std::string("/nonexistent_lenswave_dir/x.lws"), file("plain_file/x.lws")})
    io_error_of(path, [&] { ContainerWriter w(path, {ContainerPartLayout{}}); });
  // The final name is a folder: the rename fails, and the temporary goes.
  fs::create_directory(file("folder.lws"));
  {
    ContainerWriter w(file("folder.lws"), {ContainerPartLayout{}});
    w.put(0, 0, 0, 0, nullptr, 0);
    io_error_of(file("folder.lws"), [&] { w.commit(); });
    const std::string again = io_error_of(file("folder.lws"), [&] { w.commit(); });
    EXPECT_NE(again.find("an earlier write or commit failed"), std::string::npos) << again;
  }
  EXPECT_FALSE(has_temporaries(dir_));
}

// A full disk, as a file-size limit in a child process: every limit short
// of the whole file fails with an IoError and leaves nothing behind.
TEST_F(ContainerTest, FullDiskIsAnErrorAndLeavesNoFile) {
  std::mt19937 rng(4);
  const Contents c = random_contents(rng, 2);
  write_contents(file("reference.lws"), c, rng);
  const uint64_t size = fs::file_size(file("reference.lws"));
  const uint64_t index_offset = load_u64(read_file(file("reference.lws")), size - 32);
  enum : int { kIoError = 10, kCommitted = 11, kOtherError = 12 };
  const auto write_limited = [&](rlim_t limit) {
    const std::string path = file("full.lws");
    const pid_t pid = fork();
    if (pid == 0) {
      const rlimit r{limit, limit};
      setrlimit(RLIMIT_FSIZE, &r);
      int code = kCommitted;
      try {
        std::mt19937 child_rng(5);
        write_contents(path, c, child_rng, 2);
      } catch (const IoError&) {
        code = kIoError;
      } catch (...) {
        code = kOtherError;
      }
      _exit(code);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    const bool exists = fs::exists(path);
    fs::remove(path);
    return std::make_pair(code, exists);
  };
  for (uint64_t limit : {uint64_t{0}, uint64_t{7}, uint64_t{16}, uint64_t{17}, uint64_t{1000}, index_offset - 1,
                         index_offset, index_offset + 3, size - 32, size - 1}) {
    SCOPED_TRACE(limit);
    const auto [code, exists] = write_limited(limit);
    EXPECT_EQ(code, kIoError);
    EXPECT_FALSE(exists);
  }
  EXPECT_EQ(write_limited(size), std::make_pair(static_cast<int>(kCommitted), true));
  EXPECT_FALSE(has_temporaries(dir_));
}

}  // namespace
}  // namespace lw
