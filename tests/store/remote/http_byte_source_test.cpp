// Stores over HTTP(S) from a real nginx on 127.0.0.1 (nginx_fixture.h):
// what an open and a window cost (Lenswave's counters and nginx's access
// log), pixels bit-identical to the local file's through every protocol and
// fault, and the one-line errors.
#include "store/remote/http_byte_source.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <utime.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <random>
#include <thread>

#include "io/image_io.h"
#include "io/slice_source.h"
#include "pipeline/reconstruct.h"
#include "pipeline/store_build.h"
#include "store/remote/fetched_cache.h"
#include "store/remote/remote_counters.h"
#include "store/store.h"
#include "tests/io/io_test_util.h"
#include "tests/store/remote/nginx_fixture.h"

namespace lw {
namespace {

namespace fs = std::filesystem;

// One server and two stores for the whole file: nginx starts in ~0.1 s, but
// the stores take a build each.
class Remote : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    server_ = new test::NginxFixture;
    const std::string dir = test::temp_dir("remote_store");
    const Image img = test::noise_image(512, 384, {"R", "G", "B"}, PixelType::kUInt8, 11);
    write_image(dir + "/t.png", img, PixelType::kUInt8);
    StoreBuildOptions so;
    so.build.levels = 4;
    so.build.tile_size = 64;
    build_store(*open_slices({dir + "/t.png"}), server_->root() + "/t.lws", so);
    // A store smaller than the open's tail.
    write_image(dir + "/small.png", test::noise_image(128, 96, {"Y"}, PixelType::kUInt8, 12), PixelType::kUInt8);
    build_store(*open_slices({dir + "/small.png"}), server_->root() + "/small.lws", so);
    // An OpenEXR store: read through the same source, a request per read
    // the OpenEXR library makes outside what was fetched.
    so.codec = StoreCodec::kExr;
    build_store(*open_slices({dir + "/t.png"}), server_->root() + "/t.exr", so);
    fs::remove_all(dir);
  }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
  }
  void SetUp() override {
    FetchedCache::shared().clear();
    server_->clear_log();
    reset_remote_counters();
  }
  static std::string local() { return server_->root() + "/t.lws"; }
  // A source with a small open tail, so that windows need requests.
  static std::shared_ptr<const ByteSource> source(const std::string& url, RequestOptions o = {}) {
    if (o.open_tail_bytes == RequestOptions{}.open_tail_bytes) o.open_tail_bytes = 4096;
    return std::make_shared<HttpByteSource>(url, o);
  }
  static std::vector<Image> windows(const StoreReader& store, int count, unsigned seed) {
    std::mt19937 rng(seed);
    std::vector<Image> out;
    for (int i = 0; i < count; ++i) {
      const RoiRequest q{3, static_cast<int>(rng() % 48), static_cast<int>(rng() % 32), 16, 16, 2};
      out.push_back(reconstruct_roi(store, 0, q));
    }
    return out;
  }
  static void expect_same_windows(const std::shared_ptr<const ByteSource>& remote, unsigned seed) {
    const auto a = open_store(local()), b = open_store(remote);
    const std::vector<Image> wa = windows(*a, 6, seed), wb = windows(*b, 6, seed);
    for (size_t i = 0; i < wa.size(); ++i) EXPECT_EQ(wa[i].planes, wb[i].planes) << "window " << i;
    EXPECT_EQ(reconstruct_level(*a, 0, 0).planes, reconstruct_level(*b, 0, 0).planes);
  }
  static test::NginxFixture* server_;
};

test::NginxFixture* Remote::server_ = nullptr;

TEST_F(Remote, OpenIsOneSuffixRequestAndASmallStoreNeedsNoOther) {
  const std::string small = server_->root() + "/small.lws";
  ASSERT_LT(fs::file_size(small), RequestOptions{}.open_tail_bytes);
  const auto store = open_store(server_->http("/f/small.lws"));
  const RemoteCounters c = remote_counters();
  EXPECT_EQ(c.requests, 1u);
  EXPECT_EQ(c.waves, 1u);
  // Every tile from the bytes of the open, as from the file.
  EXPECT_EQ(reconstruct_level(*store, 0, 0).planes, reconstruct_level(*open_store(small), 0, 0).planes);
  EXPECT_EQ(remote_counters().requests, 1u);
  const auto log = server_->access_log();
  ASSERT_EQ(log.size(), 1u);
  EXPECT_EQ(log[0].method, "GET");  // no HEAD
  EXPECT_EQ(log[0].range, "bytes=-262144");
  EXPECT_EQ(log[0].status, "206");
  EXPECT_EQ(log[0].bytes, static_cast<long long>(fs::file_size(small)));
}

TEST_F(Remote, AStoreOpensFromItsTailAndAWindowInOneWave) {
  // The default tail (256 KiB) holds this store's trailer and root
  // directory: one request, and never one for the head (format 3).
  {
    const auto whole = open_store(source(server_->http("/f/t.lws"), [] {
      RequestOptions o;
      o.open_tail_bytes = RequestOptions{}.open_tail_bytes + 1;  // not the fixture's 4096
      return o;
    }()));
    EXPECT_EQ(remote_counters().requests, 1u);
    reset_remote_counters();
  }
  FetchedCache::shared().clear();
  server_->clear_log();
  // A 4096-byte tail misses the root directory: one more request, also at
  // the end of the file, sent with If-Match.
  const auto src = source(server_->http("/f/t.lws"));
  const std::string etag = static_cast<const HttpByteSource&>(*src).etag();
  ASSERT_GE(etag.size(), 2u);
  const auto store = open_store(src);
  EXPECT_EQ(remote_counters().requests, 2u);  // the tail, then the rest of the root directory
  const auto log = server_->access_log();
  ASSERT_EQ(log.size(), 2u);
  EXPECT_EQ(log[0].range, "bytes=-4096");
  EXPECT_NE(log[1].range.rfind("bytes=0-", 0), 0u) << log[1].range;
  // nginx logs '"' as \x22.
  EXPECT_EQ(log[1].if_match, "\\x22" + etag.substr(1, etag.size() - 2) + "\\x22");
  reset_remote_counters();
  const RoiRequest q{3, 20, 10, 16, 16, 2};
  const Image w = reconstruct_roi(*store, 0, q);
  const RemoteCounters c = remote_counters();
  EXPECT_EQ(c.waves, 1u);  // the window's footprint, planned as one batch
  EXPECT_GE(c.requests, 1u);
  // Read again with an empty tile cache: the fetched bytes serve it.
  store->clear_cache();
  EXPECT_EQ(reconstruct_roi(*store, 0, q).planes, w.planes);
  EXPECT_EQ(remote_counters().requests, c.requests);
  EXPECT_EQ(w.planes, reconstruct_roi(*open_store(local()), 0, q).planes);
  for (const auto& line : server_->access_log()) EXPECT_EQ(line.status, "206");
}

TEST_F(Remote, PixelsAreBitIdenticalOverHttp1Http2AndHttps) {
  expect_same_windows(source(server_->http("/f/t.lws")), 1);
  RequestOptions h2c;
  h2c.http2_prior_knowledge = true;
  expect_same_windows(source(server_->h2c("/f/t.lws"), h2c), 2);
  RequestOptions tls;
  tls.cacert = server_->ca_file();
  expect_same_windows(source(server_->https("/f/t.lws"), tls), 3);
  int h1 = 0, h2 = 0;
  for (const auto& line : server_->access_log()) (line.protocol == "HTTP/2.0" ? h2 : h1) += 1;
  EXPECT_GT(h1, 0);
  EXPECT_GT(h2, 0);
}

// The planner's limits at random, small enough to split and merge often:
// the same pixels whatever the plan; no request over the limit.
TEST_F(Remote, AnyPlanGivesTheSamePixels) {
  std::mt19937 rng(5);
  for (int round = 0; round < 4; ++round) {
    RequestOptions o;
    o.open_tail_bytes = 64 + rng() % 8192;
    o.merge_gap_bytes = rng() % 20000;
    o.max_request_bytes = 256 + rng() % 30000;
    o.min_request_bytes = 1 + rng() % 4096;
    server_->clear_log();
    FetchedCache::shared().clear();
    expect_same_windows(source(server_->http("/f/t.lws"), o), round);
    for (const auto& line : server_->access_log()) {
      unsigned long long a = 0, b = 0;
      if (std::sscanf(line.range.c_str(), "bytes=%llu-%llu", &a, &b) == 2) {
        EXPECT_LE(b - a + 1, std::max<uint64_t>(o.max_request_bytes, o.min_request_bytes)) << line.range;
      }
    }
  }
}

TEST_F(Remote, RetriesOn503sWithinTheCapOfRequestsInFlight) {
  RequestOptions o;
  o.max_total_connections = 4;
  o.max_request_bytes = 4096;  // many requests, so that some meet a 503
  o.merge_gap_bytes = 0;
  o.backoff_min_ms = 1;
  o.backoff_max_ms = 20;
  o.tries = 8;
  expect_same_windows(source(server_->http("/flaky/t.lws"), o), 7);
  const RemoteCounters c = remote_counters();
  EXPECT_GT(c.retries, 0u);
  EXPECT_LE(c.max_in_flight, 4u);
  int failed = 0;
  for (const auto& line : server_->access_log()) failed += line.status == "503";
  EXPECT_EQ(static_cast<uint64_t>(failed), c.retries);
}

// Retry-After as an HTTP-date (RFC 9110): the server says 2 s ahead, which
// with the date's one-second resolution is a wait of 1 to 2 s, and the
// store still reads as the local one.
TEST_F(Remote, WaitsForARetryAfterDate) {
  RequestOptions o;
  o.backoff_min_ms = 1;
  o.backoff_max_ms = 5000;
  o.tries = 3;
  const auto start = std::chrono::steady_clock::now();
  const auto remote = source(server_->http("/later/t.lws"), o);
  (void)remote->size();
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GE(waited, 0.9);
  EXPECT_LT(waited, 4.0);
  EXPECT_EQ(remote_counters().retries, 1u);
  expect_same_windows(remote, 9);
}

TEST_F(Remote, RetriesBodiesCutShort) {
  RequestOptions o;
  o.max_request_bytes = 8192;
  o.backoff_min_ms = 1;
  o.backoff_max_ms = 10;
  o.tries = 12;
  expect_same_windows(source(server_->http("/cut/t.lws"), o), 8);
  EXPECT_GT(remote_counters().retries, 0u);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const IoError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST_F(Remote, ErrorsAreOneLineNamingTheUrlAndTheCause) {
  const std::string missing = server_->http("/f/missing.lws");
  EXPECT_EQ(error_of([&] { open_store(missing); }), missing + ": HTTP 404 (not found)");
  const std::string bad = server_->http("/badrange/t.lws");
  EXPECT_NE(error_of([&] { open_store(bad); }).find(bad + ": the server answered the last 262144 bytes with Content-Range"),
            std::string::npos);
  const std::string norange = server_->http("/norange/t.lws");
  EXPECT_NE(error_of([&] { open_store(norange); }).find(norange + ": the server ignores Range requests"), std::string::npos);
  std::ofstream(server_->root() + "/plain.txt") << "hello, not a store";
  const std::string plain = server_->http("/f/plain.txt");
  EXPECT_NE(error_of([&] { open_store(plain); }).find(plain + ": not"), std::string::npos);
  const std::string refused = "http://127.0.0.1:1/t.lws";
  EXPECT_NE(error_of([&] { open_store(refused); }).find(refused + ": cannot connect"), std::string::npos);
  for (const std::string& e : {error_of([&] { open_store(missing); }), error_of([&] { open_store(bad); })})
    EXPECT_EQ(e.find('\n'), std::string::npos);
}

TEST_F(Remote, AReplacedFileIsReportedNeverMixed) {
  const std::string path = server_->root() + "/replaced.lws";
  fs::copy_file(local(), path, fs::copy_options::overwrite_existing);
  const auto store = open_store(source(server_->http("/f/replaced.lws")));
  // Another store under the same name (same size, a later mtime: a new ETag).
  const std::string next = path + ".new";
  fs::copy_file(local(), next, fs::copy_options::overwrite_existing);
  struct stat st;
  ::stat(path.c_str(), &st);
  utimbuf later{st.st_atime + 100, st.st_mtime + 100};
  ::utime(next.c_str(), &later);
  fs::rename(next, path);
  try {
    reconstruct_level(*store, 0, 0);
    ADD_FAILURE() << "read a replaced file";
  } catch (const SourceChangedError& e) {
    EXPECT_NE(std::string(e.what()).find("changed on the server since it was opened"), std::string::npos) << e.what();
  }
  bool saw_412 = false;
  for (const auto& line : server_->access_log()) saw_412 |= line.status == "412";
  EXPECT_TRUE(saw_412);
  // Opened again: the new file reads.
  EXPECT_EQ(reconstruct_level(*open_store(server_->http("/f/replaced.lws")), 0, 0).planes,
            reconstruct_level(*open_store(local()), 0, 0).planes);
}

TEST_F(Remote, CredentialsStayWithTheOriginOnRedirects) {
  RequestOptions o;
  o.headers = {"Authorization: Bearer redirect-secret", "X-Api-Key: key-secret"};
  expect_same_windows(source(server_->http("/away/t.lws"), o), 9);
  expect_same_windows(source(server_->http("/here/t.lws"), o), 10);
  int away = 0, home = 0;
  for (const auto& line : server_->access_log()) {
    if (line.port == server_->other_port()) {
      ++away;
      EXPECT_EQ(line.authorization, "-") << "the other origin got the token";
    } else if (line.uri.rfind("/f/", 0) == 0) {
      ++home;
      EXPECT_EQ(line.authorization, "Bearer redirect-secret");
    }
  }
  EXPECT_GT(away, 0);
  EXPECT_GT(home, 0);
}

TEST_F(Remote, TlsIsVerifiedUnlessInsecureIsAskedFor) {
  const std::string url = server_->https("/f/t.lws");
  const std::string e = error_of([&] { HttpByteSource s(url, RequestOptions{}); });
  EXPECT_NE(e.find(url + ": TLS: the server's certificate is not trusted"), std::string::npos) << e;
  EXPECT_NE(e.find("--cacert"), std::string::npos);
  RequestOptions insecure;
  insecure.insecure = true;
  expect_same_windows(source(url, insecure), 12);
}

// Ranges asked for by two readers at once: one request each, shared.
TEST_F(Remote, ReadersShareRequestsInFlight) {
  const auto src = source(server_->http("/slow/t.lws"));
  const std::vector<uint64_t> offsets = {10000, 400000};  // more than the merge gap apart
  const auto read_all = [&](std::vector<std::vector<uint8_t>>* out) {
    std::vector<ByteRange> ranges;
    out->assign(offsets.size(), std::vector<uint8_t>(1000));
    for (size_t i = 0; i < offsets.size(); ++i) ranges.push_back({offsets[i], 1000, (*out)[i].data()});
    src->read_ranges(ranges);
  };
  reset_remote_counters();
  std::vector<std::vector<uint8_t>> a, b;
  std::thread other([&] { read_all(&b); });
  read_all(&a);
  other.join();
  EXPECT_EQ(remote_counters().requests, offsets.size());  // not twice that
  EXPECT_EQ(a, b);
  const auto file = open_byte_source(local());
  for (size_t i = 0; i < offsets.size(); ++i) EXPECT_EQ(a[i], file->read_bytes(offsets[i], 1000));
}

// A request nobody waits for any more is dropped, not sent (here: queued
// behind a cap of one request in flight).
TEST_F(Remote, RequestsNobodyNeedsAreCancelled) {
  RequestOptions o;
  o.max_total_connections = 1;
  RangeRequest q;
  q.url = server_->http("/slow/t.lws");
  q.first = 0;
  q.last = 99;
  q.options = o;
  reset_remote_counters();
  std::shared_ptr<RangeFetch> first = fetch_range(q);
  fetch_range(q).reset();  // dropped while queued
  EXPECT_EQ(first->wait().error, "");
  EXPECT_EQ(first->wait().body->size(), 100u);
  EXPECT_EQ(remote_counters().cancelled, 1u);
  EXPECT_EQ(remote_counters().requests, 1u);
}

TEST_F(Remote, AnOpenExrStoreReadsToo) {
  const auto a = open_store(server_->root() + "/t.exr");
  const auto b = open_store(source(server_->http("/f/t.exr")));
  const RoiRequest q{3, 20, 10, 16, 16, 2};
  EXPECT_EQ(reconstruct_roi(*a, 0, q).planes, reconstruct_roi(*b, 0, q).planes);
}

TEST_F(Remote, UserinfoIsMaskedInTheName) {
  const std::string url = "http://reader:hunter2@127.0.0.1:" + std::to_string(server_->http_port()) + "/f/t.lws";
  const auto store = open_store(url);
  EXPECT_EQ(store->name(), "http://reader:***@127.0.0.1:" + std::to_string(server_->http_port()) + "/f/t.lws");
  EXPECT_EQ(error_of([&] { open_store(url + ".missing"); }).find("hunter2"), std::string::npos);
}

}  // namespace
}  // namespace lw
