#include "store/remote/url.h"

#include <algorithm>
#include <cctype>

namespace lw {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool is_secret_parameter(const std::string& name) {
  const std::string n = lower(name);
  return n == "x-amz-signature" || n == "x-amz-credential" || n == "x-amz-security-token" || n == "signature" ||
         n == "token" || n == "access_token" || n == "sig";
}

}  // namespace

bool is_remote_location(const std::string& location) {
  const size_t colon = location.find("://");
  if (colon == std::string::npos) return false;
  const std::string scheme = lower(location.substr(0, colon));
  return scheme == "http" || scheme == "https" || scheme == "s3";
}

bool parse_url(const std::string& url, UrlParts* out) {
  const size_t colon = url.find("://");
  if (colon == std::string::npos || colon == 0) return false;
  UrlParts p;
  p.scheme = lower(url.substr(0, colon));
  const size_t auth_begin = colon + 3;
  size_t auth_end = url.find_first_of("/?#", auth_begin);
  if (auth_end == std::string::npos) auth_end = url.size();
  std::string authority = url.substr(auth_begin, auth_end - auth_begin);
  const size_t at = authority.rfind('@');
  if (at != std::string::npos) {
    p.userinfo = authority.substr(0, at);
    authority = authority.substr(at + 1);
  }
  // host[:port], host possibly "[v6]".
  size_t port_colon = std::string::npos;
  if (!authority.empty() && authority[0] == '[') {
    const size_t close = authority.find(']');
    if (close == std::string::npos) return false;
    if (close + 1 < authority.size() && authority[close + 1] == ':') port_colon = close + 1;
  } else {
    port_colon = authority.rfind(':');
  }
  p.host = lower(port_colon == std::string::npos ? authority : authority.substr(0, port_colon));
  if (p.host.empty()) return false;
  if (port_colon != std::string::npos) {
    const std::string digits = authority.substr(port_colon + 1);
    if (digits.empty() || digits.size() > 5 || !std::all_of(digits.begin(), digits.end(), ::isdigit)) return false;
    p.port = std::stoi(digits);
  } else {
    p.port = p.scheme == "https" ? 443 : p.scheme == "http" ? 80 : 0;
  }
  p.path = auth_end < url.size() && url[auth_end] == '/' ? url.substr(auth_end) : "/" + url.substr(auth_end);
  *out = std::move(p);
  return true;
}

std::string url_origin(const std::string& url) {
  UrlParts p;
  if (!parse_url(url, &p)) return url;
  return p.scheme + "://" + p.host + ":" + std::to_string(p.port);
}

std::string mask_url(const std::string& url) {
  std::string s = url;
  // Userinfo: everything after the first ':' of it is a password.
  const size_t colon = s.find("://");
  if (colon != std::string::npos) {
    const size_t auth_begin = colon + 3;
    size_t auth_end = s.find_first_of("/?#", auth_begin);
    if (auth_end == std::string::npos) auth_end = s.size();
    const size_t at = s.rfind('@', auth_end);
    if (at != std::string::npos && at >= auth_begin) {
      const std::string userinfo = s.substr(auth_begin, at - auth_begin);
      const size_t c = userinfo.find(':');
      const std::string shown = c == std::string::npos ? "***" : userinfo.substr(0, c) + ":***";
      s = s.substr(0, auth_begin) + shown + s.substr(at);
    }
  }
  // Query: secret parameters' values.
  const size_t q = s.find('?');
  if (q == std::string::npos) return s;
  const size_t hash = s.find('#', q);
  const std::string tail = hash == std::string::npos ? "" : s.substr(hash);
  const std::string query = s.substr(q + 1, (hash == std::string::npos ? s.size() : hash) - q - 1);
  std::string out = s.substr(0, q + 1);
  size_t begin = 0;
  while (begin <= query.size()) {
    size_t end = query.find('&', begin);
    if (end == std::string::npos) end = query.size();
    const std::string item = query.substr(begin, end - begin);
    const size_t eq = item.find('=');
    if (begin > 0) out += '&';
    out += eq != std::string::npos && is_secret_parameter(item.substr(0, eq)) ? item.substr(0, eq) + "=***" : item;
    begin = end + 1;
  }
  return out + tail;
}

}  // namespace lw
