#include "store/remote/request_options.h"

#include <cstdlib>
#include <mutex>
#include <stdexcept>

namespace lw {

namespace {

std::mutex g_mutex;
RequestOptions g_options;

}  // namespace

void check_header(const std::string& header) {
  const size_t colon = header.find(':');
  if (colon == std::string::npos || colon == 0 || header.find_first_of("\r\n") != std::string::npos ||
      header.substr(0, colon).find_first_of(" \t") != std::string::npos)
    throw std::invalid_argument("a request header must be \"Name: value\" on one line");
}

void set_request_options(const RequestOptions& options) {
  for (const std::string& h : options.headers) check_header(h);
  std::lock_guard<std::mutex> lock(g_mutex);
  g_options = options;
}

RequestOptions request_options() {
  RequestOptions o;
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    o = g_options;
  }
  if (const char* env = std::getenv("LENSWAVE_HTTP_HEADERS")) {
    const std::string all = env;
    size_t begin = 0;
    while (begin < all.size()) {
      size_t end = all.find('\n', begin);
      if (end == std::string::npos) end = all.size();
      std::string line = all.substr(begin, end - begin);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (!line.empty()) {
        check_header(line);
        o.headers.push_back(line);
      }
      begin = end + 1;
    }
  }
  return o;
}

}  // namespace lw
