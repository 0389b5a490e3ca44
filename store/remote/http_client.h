// Byte-range requests over HTTP(S) on libcurl's multi interface: one I/O
// thread for the process drives every transfer, so connections are reused
// across stores, HTTP/2 streams share a connection, and the caps on
// connections (per host and in all) and on requests in flight hold for the
// whole process. Callers start requests, then wait; nothing here decodes.
//
// Each request is checked as it completes, and retried here when the fault
// is passing: 429 and 5xx (Retry-After honoured), connection resets, HTTP/2
// errors, a body cut short. Every 206's Content-Range must name exactly the
// bytes asked for; a 200 to a range request (a server that ignores Range)
// is aborted at its first byte, not downloaded. Redirects are followed here,
// not by libcurl, so that the extra headers and S3 credentials stay with the
// store's own origin (scheme, host, port).
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "store/remote/request_options.h"

namespace lw {

// S3 signing of a request (CURLOPT_AWS_SIGV4), for s3:// stores.
struct AwsSigning {
  std::string region;
  std::string access_key, secret_key, session_token;
};

struct RangeRequest {
  std::string url;        // as sent (userinfo, if any, becomes Basic auth)
  std::string shown_url;  // the masked URL, for messages
  // Bytes first..last (inclusive); or, when suffix > 0, the file's last
  // `suffix` bytes (Range: bytes=-suffix; all of a smaller file).
  uint64_t first = 0, last = 0, suffix = 0;
  uint64_t known_size = 0;  // the file's size, once known (0: not yet)
  std::string if_match;     // the ETag the file had at open ("" : none)
  std::shared_ptr<const AwsSigning> aws;  // null: not signed
  RequestOptions options;
};

struct RangeResponse {
  std::string error;     // "" when the bytes arrived; else the cause, one line, no URL
  bool changed = false;  // the file is not the one opened (412, another ETag)
  uint64_t first = 0, total = 0;  // from the Content-Range
  std::string etag;
  std::shared_ptr<const std::vector<uint8_t>> body;
};

// A request started on the I/O thread. Destroying the last handle of one
// still in flight cancels it (nobody needs its bytes any more).
class RangeFetch {
 public:
  RangeFetch() = default;
  virtual ~RangeFetch() = default;
  RangeFetch(const RangeFetch&) = delete;
  RangeFetch& operator=(const RangeFetch&) = delete;
  // Blocks until the request completed (after its retries).
  virtual const RangeResponse& wait() const = 0;
};

// libcurl lives in liblenswave_curl.so (store/remote/curl_module.h), loaded
// by the first call; throws IoError naming the module when it cannot be.
std::shared_ptr<RangeFetch> fetch_range(RangeRequest request);

}  // namespace lw
