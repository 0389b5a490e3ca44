#include "viewer/url_display.h"

#include <algorithm>
#include <cctype>

namespace lw::viewer {
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool secret_parameter(const std::string& name) {
  const std::string n = lower(name);
  for (const char* word : {"token", "signature", "credential", "key", "password", "secret", "sig"})
    if (n.find(word) != std::string::npos) return true;
  return false;
}

// Where a URL that starts at `from` ends: at white space or a quote.
size_t url_end(const std::string& s, size_t from) {
  size_t e = from;
  while (e < s.size() && !std::isspace(static_cast<unsigned char>(s[e])) && s[e] != '"' && s[e] != '\'') ++e;
  return e;
}

std::string mask_url(std::string u) {
  const size_t scheme = u.find("://");
  const size_t authority = scheme + 3;
  const size_t path = std::min(u.find_first_of("/?#", authority), u.size());
  const size_t at = u.rfind('@', path);
  if (at != std::string::npos && at >= authority) {
    const size_t colon = u.find(':', authority);
    if (colon != std::string::npos && colon < at) u.replace(colon + 1, at - colon - 1, "***");
    else u.replace(authority, at - authority, "***");  // a bare token as the user name
  }
  const size_t query = u.find('?');
  if (query == std::string::npos) return u;
  std::string out = u.substr(0, query + 1);
  size_t i = query + 1;
  while (i <= u.size()) {
    const size_t amp = std::min(u.find_first_of("&#", i), u.size());
    const std::string param = u.substr(i, amp - i);
    const size_t eq = param.find('=');
    if (eq != std::string::npos && secret_parameter(param.substr(0, eq))) out += param.substr(0, eq + 1) + "***";
    else out += param;
    if (amp >= u.size()) break;
    out += u[amp];
    if (u[amp] == '#') {
      out += u.substr(amp + 1);
      break;
    }
    i = amp + 1;
  }
  return out;
}

}  // namespace

bool is_url(const std::string& location) {
  const size_t scheme = location.find("://");
  if (scheme == std::string::npos || scheme == 0) return false;
  return std::all_of(location.begin(), location.begin() + static_cast<std::ptrdiff_t>(scheme), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '-' || c == '.';
  });
}

std::string mask_credentials(const std::string& text) {
  std::string out;
  size_t i = 0;
  for (;;) {
    const size_t scheme = text.find("://", i);
    if (scheme == std::string::npos) break;
    size_t start = scheme;
    while (start > i && (std::isalnum(static_cast<unsigned char>(text[start - 1])) || text[start - 1] == '+' ||
                         text[start - 1] == '-' || text[start - 1] == '.'))
      --start;
    if (start == scheme) {  // "://" with no scheme before it
      out += text.substr(i, scheme + 3 - i);
      i = scheme + 3;
      continue;
    }
    const size_t end = url_end(text, scheme + 3);
    out += text.substr(i, start - i);
    out += mask_url(text.substr(start, end - start));
    i = end;
  }
  return out + text.substr(i);
}

}  // namespace lw::viewer
