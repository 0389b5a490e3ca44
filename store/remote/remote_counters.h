// What remote reads cost, summed over every remote source of the process:
// for `lenswave bench store URL`, the viewer's readout and the tests.
#pragma once
#include <cstdint>

namespace lw {

struct RemoteCounters {
  uint64_t requests = 0;       // HTTP requests sent, retries and redirects included
  uint64_t bytes = 0;          // body bytes received
  uint64_t waves = 0;          // sets of requests issued together: an open, a read_ranges that needed the network
  uint64_t max_in_flight = 0;  // most requests in flight at once since the last reset
  uint64_t retries = 0;        // requests sent again after a fault
  uint64_t cache_hits = 0;     // ranges served from fetched bytes (the open's tail, the fetched-byte cache, a request in flight)
  uint64_t cancelled = 0;      // requests dropped because nobody waited for them any more
};

RemoteCounters remote_counters();
void reset_remote_counters();

// For the remote source and its I/O thread.
namespace remote_count {
void request();
void bytes(uint64_t n);
void wave();
void retry();
void cache_hit();
void cancelled();
void in_flight(uint64_t now);
}  // namespace remote_count

}  // namespace lw
