// S3 signing. No S3 server ships with Debian, so: a reference SigV4 signer
// (written here from the AWS documentation) reproduces AWS's published
// example, and then verifies, as S3 would, the requests libcurl signed for
// an s3:// store and nginx received.
#include <gtest/gtest.h>
#include <openssl/hmac.h>
#include <openssl/sha.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "pipeline/reconstruct.h"
#include "store/remote/fetched_cache.h"
#include "store/remote/s3_location.h"
#include "store/store.h"
#include "tests/store/remote/nginx_fixture.h"

namespace lw {
namespace {

std::string hex(const unsigned char* p, size_t n) {
  static const char* d = "0123456789abcdef";
  std::string s;
  for (size_t i = 0; i < n; ++i) {
    s += d[p[i] >> 4];
    s += d[p[i] & 15];
  }
  return s;
}

std::string sha256_hex(const std::string& s) {
  unsigned char out[SHA256_DIGEST_LENGTH];
  SHA256(reinterpret_cast<const unsigned char*>(s.data()), s.size(), out);
  return hex(out, sizeof out);
}

std::string hmac(const std::string& key, const std::string& msg) {
  unsigned char out[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  HMAC(EVP_sha256(), key.data(), static_cast<int>(key.size()), reinterpret_cast<const unsigned char*>(msg.data()),
       msg.size(), out, &n);
  return std::string(reinterpret_cast<char*>(out), n);
}

// SigV4 of a request with no query string; `headers` are the signed ones,
// lower-case names; S3 takes the payload hash from x-amz-content-sha256.
std::string sigv4_signature(const std::string& method, const std::string& uri,
                            const std::map<std::string, std::string>& headers, const std::string& amz_date,
                            const std::string& region, const std::string& secret) {
  std::string canonical_headers, signed_headers;
  for (const auto& [name, value] : headers) {
    canonical_headers += name + ":" + value + "\n";
    signed_headers += (signed_headers.empty() ? "" : ";") + name;
  }
  const std::string canonical = method + "\n" + uri + "\n\n" + canonical_headers + "\n" + signed_headers + "\n" +
                                headers.at("x-amz-content-sha256");
  const std::string day = amz_date.substr(0, 8);
  const std::string scope = day + "/" + region + "/s3/aws4_request";
  const std::string to_sign = "AWS4-HMAC-SHA256\n" + amz_date + "\n" + scope + "\n" + sha256_hex(canonical);
  const std::string key = hmac(hmac(hmac(hmac("AWS4" + secret, day), region), "s3"), "aws4_request");
  const std::string sig = hmac(key, to_sign);
  return hex(reinterpret_cast<const unsigned char*>(sig.data()), sig.size());
}

const char* kEmptyHash = "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855";

// docs.aws.amazon.com/AmazonS3/latest/API/sig-v4-header-based-auth.html, "Example: GET Object".
TEST(SigV4, ReproducesAwsPublishedExample) {
  const std::map<std::string, std::string> headers = {{"host", "examplebucket.s3.amazonaws.com"},
                                                      {"range", "bytes=0-9"},
                                                      {"x-amz-content-sha256", kEmptyHash},
                                                      {"x-amz-date", "20130524T000000Z"}};
  EXPECT_EQ(sigv4_signature("GET", "/test.txt", headers, "20130524T000000Z", "us-east-1",
                            "wJalrXUtnFEMI/K7MDENG/bPxRfiCYEXAMPLEKEY"),
            "f0e8bdb87c964420e857bd35b5d6ed310bd44f0170aba48dd91039c6036bdb41");
}

TEST(SigV4, S3LocationsBecomeUrls) {
  ::unsetenv("AWS_ENDPOINT_URL");
  ::unsetenv("AWS_ENDPOINT_URL_S3");
  ::setenv("AWS_REGION", "eu-west-3", 1);
  EXPECT_EQ(resolve_s3_location("s3://my-bucket/a/b c.lws").url, "https://my-bucket.s3.eu-west-3.amazonaws.com/a/b%20c.lws");
  EXPECT_EQ(resolve_s3_location("s3://my.bucket/k.lws").url, "https://s3.eu-west-3.amazonaws.com/my.bucket/k.lws");
  ::setenv("AWS_ENDPOINT_URL", "http://127.0.0.1:9000/", 1);
  EXPECT_EQ(resolve_s3_location("s3://b/k.lws").url, "http://127.0.0.1:9000/b/k.lws");
  EXPECT_THROW(resolve_s3_location("s3://bucket-only"), std::invalid_argument);
  ::unsetenv("AWS_ENDPOINT_URL");
  ::unsetenv("AWS_REGION");
}

std::string field(const std::string& auth, const std::string& name) {
  const size_t at = auth.find(name + "=");
  if (at == std::string::npos) return "";
  const size_t begin = at + name.size() + 1, end = auth.find_first_of(", ", begin);
  return auth.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
}

TEST(SigV4, RequestsForAnS3StoreVerifyAsS3WouldCheckThem) {
  test::NginxFixture server;
  // A few bytes that are not a store: the open (one signed request) is all we need.
  std::ofstream(server.root() + "/key.lws") << std::string(5000, 'x');
  const std::string secret = "wJalrXUtnFEMI/K7MDENG/bPxRfiCYEXAMPLEKEY";
  ::setenv("AWS_ACCESS_KEY_ID", "AKIDEXAMPLE", 1);
  ::setenv("AWS_SECRET_ACCESS_KEY", secret.c_str(), 1);
  ::setenv("AWS_SESSION_TOKEN", "session-token-example", 1);
  ::setenv("AWS_REGION", "us-west-2", 1);
  ::setenv("AWS_ENDPOINT_URL", server.http("").c_str(), 1);
  std::string error;
  try {
    open_store("s3://bucket/key.lws");
  } catch (const std::exception& e) {
    error = e.what();
  }
  for (const char* v : {"AWS_ACCESS_KEY_ID", "AWS_SECRET_ACCESS_KEY", "AWS_SESSION_TOKEN", "AWS_REGION", "AWS_ENDPOINT_URL"})
    ::unsetenv(v);
  EXPECT_EQ(error, "s3://bucket/key.lws: not an OpenEXR file or a Lenswave store");
  const auto log = server.access_log();
  ASSERT_EQ(log.size(), 1u);
  const test::AccessLine& line = log[0];
  EXPECT_EQ(line.uri, "/bucket/key.lws");
  EXPECT_EQ(line.status, "206");
  ASSERT_EQ(line.authorization.rfind("AWS4-HMAC-SHA256 ", 0), 0u) << line.authorization;
  EXPECT_EQ(line.authorization.find(secret), std::string::npos);
  EXPECT_EQ(field(line.authorization, "Credential"), "AKIDEXAMPLE/" + line.amz_date.substr(0, 8) + "/us-west-2/s3/aws4_request");
  EXPECT_EQ(line.amz_sha256, "UNSIGNED-PAYLOAD");  // S3 requires the header; 7.88 would not send it
  // Rebuild the signature from what nginx received.
  const std::map<std::string, std::string> received = {{"host", line.host},
                                                       {"range", line.range},
                                                       {"x-amz-content-sha256", line.amz_sha256},
                                                       {"x-amz-date", line.amz_date},
                                                       {"x-amz-security-token", "session-token-example"}};
  std::map<std::string, std::string> signed_headers;
  std::stringstream names(field(line.authorization, "SignedHeaders"));
  for (std::string n; std::getline(names, n, ';');) {
    ASSERT_TRUE(received.count(n)) << "signed a header the test does not log: " << n;
    signed_headers[n] = received.at(n);
  }
  for (const char* must : {"host", "x-amz-content-sha256", "x-amz-date"}) EXPECT_TRUE(signed_headers.count(must)) << must;
  EXPECT_EQ(field(line.authorization, "Signature"),
            sigv4_signature("GET", "/bucket/key.lws", signed_headers, line.amz_date, "us-west-2", secret));
}

}  // namespace
}  // namespace lw
