// The command line on a URL: info, roi, verify and bench store read a store
// over HTTP as from its file; secrets never reach any output.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/image_io.h"
#include "tests/io/io_test_util.h"
#include "tests/store/remote/nginx_fixture.h"
#include "tests/test_util.h"

namespace lw {
namespace {

namespace fs = std::filesystem;

class RemoteCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    server_ = new test::NginxFixture;
    const std::string root = server_->root();
    // 3 slices of 128x96 RGB (a slice step has a next slice), smaller than
    // the open's tail.
    std::string slices;
    for (int s = 0; s < 3; ++s) {
      const std::string path = root + "/s" + std::to_string(s) + ".png";
      write_image(path, test::noise_image(128, 96, {"R", "G", "B"}, PixelType::kUInt8, 20 + s), PixelType::kUInt8);
      slices += " " + path;
    }
    const auto [code, out] = run(std::string(LENSWAVE_BIN) + " build" + slices + " -o " + root + "/t.lws --levels 4");
    ASSERT_EQ(code, 0) << out;
    slices_ = slices;
  }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
  }
  static std::pair<int, std::string> run(const std::string& cmd) { return test::run_command(cmd); }
  static std::pair<int, std::string> lenswave(const std::string& args, const std::string& env = "") {
    return run(env + " " + LENSWAVE_BIN + " " + args);
  }
  static test::NginxFixture* server_;
  static std::string slices_;
};

test::NginxFixture* RemoteCli::server_ = nullptr;
std::string RemoteCli::slices_;

TEST_F(RemoteCli, CommandsReadAUrlAsTheFile) {
  const std::string local = server_->root() + "/t.lws", url = server_->http("/f/t.lws");
  const auto [c1, info_local] = lenswave("info --json " + local);
  const auto [c2, info_url] = lenswave("info --json " + url);
  ASSERT_EQ(c1, 0) << info_local;
  ASSERT_EQ(c2, 0) << info_url;
  EXPECT_NE(info_url.find("\"levels\": 4"), std::string::npos) << info_url;
  const std::string dir = test::temp_dir("remote_cli");
  ASSERT_EQ(lenswave("roi " + local + " --context-level 3 --at 4,4 --size 8 --levels 2 -o " + dir + "/a.tif").first, 0);
  ASSERT_EQ(lenswave("roi " + url + " --context-level 3 --at 4,4 --size 8 --levels 2 -o " + dir + "/b.tif").first, 0);
  EXPECT_TRUE(read_image(dir + "/a.tif").planes == read_image(dir + "/b.tif").planes);
  const auto [c3, verified] = lenswave("verify" + slices_ + " " + url);
  EXPECT_EQ(c3, 0) << verified;
  fs::remove_all(dir);
}

// libcurl and the ~30 libraries it needs are loaded by the first URL
// (store/remote/curl_module.h), not by every command.
TEST_F(RemoteCli, LibcurlIsLoadedOnlyWhenAUrlIsOpened) {
  const auto [c1, local] = lenswave("info " + server_->root() + "/t.lws", "LD_DEBUG=files");
  ASSERT_EQ(c1, 0) << local;
  EXPECT_EQ(local.find("libcurl"), std::string::npos) << "a local store loaded libcurl";
  const auto [c2, url] = lenswave("info " + server_->http("/f/t.lws"), "LD_DEBUG=files");
  ASSERT_EQ(c2, 0) << url;
  EXPECT_NE(url.find("liblenswave_curl.so"), std::string::npos) << url.substr(0, 2000);
  EXPECT_NE(url.find("libcurl"), std::string::npos) << url.substr(0, 2000);
}

TEST_F(RemoteCli, BenchStorePrintsRequestsBytesAndWaves) {
  const auto [code, out] =
      lenswave("bench store " + server_->http("/slow/t.lws") + " --context-level 4 --levels 2 --size 4 --windows 2");
  ASSERT_EQ(code, 0) << out;
  for (const char* key : {"\"remote\": {\"open\": {", "\"cold_window\": {", "\"neighbour_window\": {",
                          "\"slice_step\": {\"ms\": ", "\"requests\": ", "\"bytes\": ", "\"waves\": ",
                          "\"max_in_flight\": ", "\"retries\": "})
    EXPECT_NE(out.find(key), std::string::npos) << key << " in " << out;
  // The store is smaller than the open's tail: one request opens it, and
  // every read after it is served from those bytes.
  EXPECT_NE(out.find("\"open\": {\"ms\": "), std::string::npos);
  const size_t open = out.find("\"open\": {");
  EXPECT_EQ(out.substr(out.find("\"requests\": ", open), 14), "\"requests\": 1,") << out;
  EXPECT_NE(out.find("\"slice_step\": {\"ms\": "), std::string::npos);
  const size_t step = out.find("\"slice_step\": {");
  EXPECT_EQ(out.substr(out.find("\"requests\": ", step), 14), "\"requests\": 0,") << out;
}

TEST_F(RemoteCli, SecretsNeverShow) {
  const std::string env = "LENSWAVE_HTTP_HEADERS='Authorization: Bearer tok-SECRET-123'";
  const std::string port = std::to_string(server_->http_port());
  for (const std::string& url : {server_->http("/f/missing.lws"), server_->http("/f/t.lws"),
                                 "http://u:pw-SECRET-456@127.0.0.1:" + port + "/f/nothing.lws",
                                 server_->http("/f/t.lws?X-Amz-Signature=sig-SECRET-789")}) {
    for (const std::string& cmd : {"info " + url, "info --json " + url, "roi " + url + " --context-level 9 --at 0,0",
                                   "bench store " + url + " --context-level 99 --levels 1"}) {
      const auto [code, out] = lenswave(cmd, env);
      EXPECT_EQ(out.find("SECRET"), std::string::npos) << cmd << ": " << out;
    }
  }
  const auto [code, out] = lenswave("info http://u:pw-SECRET-456@127.0.0.1:" + port + "/f/nothing.lws");
  EXPECT_NE(code, 0);
  EXPECT_EQ(out, "lenswave: info: http://u:***@127.0.0.1:" + port + "/f/nothing.lws: HTTP 404 (not found)\n");
  // The token did go to the server (nginx logs it): it was set, not lost.
  bool sent = false;
  for (const auto& line : server_->access_log()) sent |= line.authorization == "Bearer tok-SECRET-123";
  EXPECT_TRUE(sent);
}

TEST_F(RemoteCli, SelfSignedIsRefusedWithoutCacertOrInsecure) {
  const std::string url = server_->https("/f/t.lws");
  const auto [c1, refused] = lenswave("info " + url);
  EXPECT_NE(c1, 0);
  EXPECT_NE(refused.find("lenswave: info: " + url + ": TLS: the server's certificate is not trusted"), std::string::npos)
      << refused;
  EXPECT_EQ(lenswave("info " + url + " --cacert " + server_->ca_file()).first, 0);
  EXPECT_EQ(lenswave("info " + url + " --insecure").first, 0);
  EXPECT_NE(lenswave("info " + url + " --header nocolon").first, 0);
}

}  // namespace
}  // namespace lw
