#include "store/remote/remote_counters.h"

#include <atomic>

namespace lw {

namespace {

std::atomic<uint64_t> g_requests{0}, g_bytes{0}, g_waves{0}, g_max_in_flight{0}, g_retries{0}, g_cache_hits{0}, g_cancelled{0};

}  // namespace

RemoteCounters remote_counters() {
  RemoteCounters c;
  c.requests = g_requests.load();
  c.bytes = g_bytes.load();
  c.waves = g_waves.load();
  c.max_in_flight = g_max_in_flight.load();
  c.retries = g_retries.load();
  c.cache_hits = g_cache_hits.load();
  c.cancelled = g_cancelled.load();
  return c;
}

void reset_remote_counters() {
  g_requests = 0;
  g_bytes = 0;
  g_waves = 0;
  g_max_in_flight = 0;
  g_retries = 0;
  g_cache_hits = 0;
  g_cancelled = 0;
}

namespace remote_count {
void request() { ++g_requests; }
void bytes(uint64_t n) { g_bytes += n; }
void wave() { ++g_waves; }
void retry() { ++g_retries; }
void cache_hit() { ++g_cache_hits; }
void cancelled() { ++g_cancelled; }
void in_flight(uint64_t now) {
  uint64_t seen = g_max_in_flight.load();
  while (now > seen && !g_max_in_flight.compare_exchange_weak(seen, now)) {
  }
}
}  // namespace remote_count

}  // namespace lw
