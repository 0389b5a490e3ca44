// The interface between the program and liblenswave_curl.so, the module
// that holds libcurl (store/remote/curl_http_client.cpp): loaded when a
// store is opened at a URL (store/remote/http_client.cpp), so that the
// commands that never open one never load libcurl and its ~30 libraries
// (twice, with the CLI's huge-page re-exec: cli/huge_page_heap.h).
// Module and program are built together; C++ types cross, one libstdc++.
#pragma once
#include <cstdint>
#include <memory>

#include "store/remote/http_client.h"

namespace lw {

// The program's request counters (store/remote/remote_counters.h), which
// the module's I/O thread updates.
struct CurlModuleHost {
  void (*request)();
  void (*bytes)(uint64_t n);
  void (*retry)();
  void (*cancelled)();
  void (*in_flight)(uint64_t now);
};

struct CurlModule {
  std::shared_ptr<RangeFetch> (*fetch_range)(RangeRequest request);
};

}  // namespace lw

// The module's one exported symbol (store/remote/curl_module.map).
extern "C" const lw::CurlModule* lenswave_curl_module(const lw::CurlModuleHost* host);
