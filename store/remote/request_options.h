// How remote stores are requested: process-wide, set once by the command
// line (--header, --cacert, --insecure), the viewer or Python before stores
// are opened; each source copies them when it opens.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace lw {

struct RequestOptions {
  // Extra request headers, "Name: value" (e.g. "Authorization: Bearer ...").
  // Sent to the store's own origin only, never after a redirect elsewhere.
  std::vector<std::string> headers;
  std::string cacert;     // a PEM file of CAs to trust instead of the system store
  bool insecure = false;  // no TLS verification: only when a user asks for it
  // h2c with prior knowledge on plain http (the server must speak HTTP/2;
  // https negotiates HTTP/2 by ALPN whenever the server offers it).
  bool http2_prior_knowledge = false;

  // Connections and faults.
  int max_host_connections = 16;
  int max_total_connections = 64;  // also the most requests in flight
  long connect_timeout_ms = 10000;
  // No total timeout (a 16 MiB request on a slow link is fine); a transfer
  // slower than this many bytes/s for this long is a fault.
  long low_speed_bytes = 1024;
  long low_speed_seconds = 20;
  int tries = 5;  // attempts per request on 429, 5xx, resets, HTTP/2 errors
  int backoff_min_ms = 100, backoff_max_ms = 2000;

  // The read planner.
  size_t open_tail_bytes = 256u << 10;  // the suffix range of the open
  size_t merge_gap_bytes = 256u << 10;  // gaps up to this are fetched, not split
  size_t max_request_bytes = 16u << 20;
  size_t min_request_bytes = 64u << 10;  // a small read (a header) brings its neighbourhood
  size_t cache_bytes = 64u << 20;        // fetched bytes kept, all sources together
};

// The options every remote source opened from now on uses.
void set_request_options(const RequestOptions& options);
// The options set, with the headers of $LENSWAVE_HTTP_HEADERS (one
// "Name: value" a line) after those set.
RequestOptions request_options();

// Throws std::invalid_argument naming the problem when a header is not
// "Name: value" (or carries a line break).
void check_header(const std::string& header);

}  // namespace lw
