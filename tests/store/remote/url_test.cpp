#include "store/remote/url.h"

#include <gtest/gtest.h>

namespace lw {
namespace {

TEST(Url, RemoteLocationsAreHttpHttpsAndS3) {
  EXPECT_TRUE(is_remote_location("http://a/b.lws"));
  EXPECT_TRUE(is_remote_location("HTTPS://a/b.lws"));
  EXPECT_TRUE(is_remote_location("s3://bucket/key.lws"));
  EXPECT_FALSE(is_remote_location("/data/b.lws"));
  EXPECT_FALSE(is_remote_location("file://a/b.lws"));
  EXPECT_FALSE(is_remote_location("my http://folder"));
}

TEST(Url, PartsAndOrigin) {
  UrlParts p;
  ASSERT_TRUE(parse_url("https://u:p@Example.COM:8443/x/y.lws?a=1", &p));
  EXPECT_EQ(p.scheme, "https");
  EXPECT_EQ(p.userinfo, "u:p");
  EXPECT_EQ(p.host, "example.com");
  EXPECT_EQ(p.port, 8443);
  EXPECT_EQ(p.path, "/x/y.lws?a=1");
  EXPECT_EQ(url_origin("http://h/x"), "http://h:80");
  EXPECT_EQ(url_origin("http://h:80/y"), url_origin("http://H/x"));
  EXPECT_NE(url_origin("http://h:81/x"), url_origin("http://h/x"));
  EXPECT_NE(url_origin("https://h/x"), url_origin("http://h/x"));
  ASSERT_TRUE(parse_url("http://[::1]:9/a", &p));
  EXPECT_EQ(p.host, "[::1]");
  EXPECT_EQ(p.port, 9);
  EXPECT_FALSE(parse_url("http://h:99999999/a", &p));
  EXPECT_FALSE(parse_url("no-scheme", &p));
}

TEST(Url, SecretsAreMasked) {
  EXPECT_EQ(mask_url("http://user:pass@h/a.lws"), "http://user:***@h/a.lws");
  EXPECT_EQ(mask_url("http://token@h/a.lws"), "http://***@h/a.lws");
  EXPECT_EQ(mask_url("http://h/a.lws"), "http://h/a.lws");
  EXPECT_EQ(mask_url("https://b.s3.amazonaws.com/k?X-Amz-Algorithm=AWS4-HMAC-SHA256&X-Amz-Credential=AKIA%2F1"
                     "&X-Amz-Signature=abcdef&x-amz-security-token=t"),
            "https://b.s3.amazonaws.com/k?X-Amz-Algorithm=AWS4-HMAC-SHA256&X-Amz-Credential=***"
            "&X-Amz-Signature=***&x-amz-security-token=***");
  EXPECT_EQ(mask_url("https://h/a?sig=1&v=2#frag"), "https://h/a?sig=***&v=2#frag");
  // An '@' in the path is not userinfo.
  EXPECT_EQ(mask_url("http://h/a@b.lws"), "http://h/a@b.lws");
}

}  // namespace
}  // namespace lw
