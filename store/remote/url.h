// URLs as the remote byte source sees them: which locations are remote, the
// parts of an http(s) URL that decide where credentials may go (its origin),
// and the printable form with every secret masked (userinfo, the signature
// and token of a presigned URL), for names, errors and logs.
#pragma once
#include <string>

namespace lw {

// http://, https:// or s3:// (case-insensitive scheme).
bool is_remote_location(const std::string& location);

struct UrlParts {
  std::string scheme;    // lower case: "http", "https", "s3"
  std::string userinfo;  // "user:password" or empty
  std::string host;      // lower case, brackets kept for IPv6
  int port = 0;          // the explicit port, else the scheme's default (80, 443; 0 for s3)
  std::string path;      // from the first '/' (or "/"), query included
};

// Splits an absolute URL. Returns false where it is not one.
bool parse_url(const std::string& url, UrlParts* out);

// scheme, host and port: a redirect that changes any of them leaves the
// origin, and credentials stay behind.
std::string url_origin(const std::string& url);

// The URL as it may be shown: "user:***@" for userinfo, "***" for the
// values of query parameters that are credentials (X-Amz-Signature,
// X-Amz-Credential, X-Amz-Security-Token, Signature, token, access_token).
std::string mask_url(const std::string& url);

}  // namespace lw
