#include "viewer/url_display.h"

#include <gtest/gtest.h>

namespace lw::viewer {
namespace {

TEST(UrlDisplay, CredentialsNeverShow) {
  EXPECT_EQ(mask_credentials("https://user:s3cret@host.example/a/b.lws"), "https://user:***@host.example/a/b.lws");
  EXPECT_EQ(mask_credentials("https://tok3n@host/b.lws"), "https://***@host/b.lws");
  EXPECT_EQ(mask_credentials("s3://bucket/key/b.lws"), "s3://bucket/key/b.lws");
  EXPECT_EQ(mask_credentials("http://127.0.0.1:8080/b.lws"), "http://127.0.0.1:8080/b.lws");  // a port is no password
  EXPECT_EQ(mask_credentials("https://h/b.lws?X-Amz-Signature=abc&part=2&X-Amz-Credential=AK%2F1&token=zz#f"),
            "https://h/b.lws?X-Amz-Signature=***&part=2&X-Amz-Credential=***&token=***#f");
  // Inside an error message, and an @ in the path is not userinfo.
  EXPECT_EQ(mask_credentials("https://u:p@h/x.lws: HTTP 403 (see https://h/docs@v2)"),
            "https://u:***@h/x.lws: HTTP 403 (see https://h/docs@v2)");
  EXPECT_EQ(mask_credentials("/data/a:b@c.lws: no such file"), "/data/a:b@c.lws: no such file");
  for (const std::string secret : {"hunter2", "p@ss", "a:b"}) {
    const std::string shown = mask_credentials("cannot open https://me:" + secret + "@host/s.lws");
    EXPECT_EQ(shown.find(secret), std::string::npos) << shown;
  }
}

TEST(UrlDisplay, UrlOrPath) {
  EXPECT_TRUE(is_url("https://h/x.lws"));
  EXPECT_TRUE(is_url("s3://b/x.lws"));
  EXPECT_FALSE(is_url("/tmp/x.lws"));
  EXPECT_FALSE(is_url("x.lws"));
  EXPECT_FALSE(is_url("://x"));
  EXPECT_FALSE(is_url("/a/b://c"));
}

}  // namespace
}  // namespace lw::viewer
