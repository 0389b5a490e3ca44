// fetch_range through liblenswave_curl.so, loaded on the first request
// (store/remote/curl_module.h says why).
#include "store/remote/http_client.h"

#include <mutex>

#include "io/module_loader.h"
#include "store/remote/curl_module.h"
#include "store/remote/remote_counters.h"

#ifndef LENSWAVE_CURL_MODULE_BUILD_PATH
#define LENSWAVE_CURL_MODULE_BUILD_PATH ""
#endif

namespace lw {
namespace {

const CurlModule& curl_module() {
  // A failed load is retried on the next call (and fails the same way).
  static std::mutex m;
  static const CurlModule* module = nullptr;
  static const CurlModuleHost host{remote_count::request, remote_count::bytes, remote_count::retry,
                                   remote_count::cancelled, remote_count::in_flight};
  std::lock_guard<std::mutex> lock(m);
  if (!module) {
    using Entry = decltype(&lenswave_curl_module);
    auto entry = reinterpret_cast<Entry>(load_module_entry("liblenswave_curl.so", "LENSWAVE_CURL_MODULE",
                                                           LENSWAVE_CURL_MODULE_BUILD_PATH, "lenswave_curl_module",
                                                           "libcurl", "reading stores at http, https and s3 URLs"));
    module = entry(&host);
  }
  return *module;
}

}  // namespace

std::shared_ptr<RangeFetch> fetch_range(RangeRequest request) { return curl_module().fetch_range(std::move(request)); }

}  // namespace lw
