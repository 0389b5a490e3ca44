// liblenswave_curl.so: fetch_range on libcurl (store/remote/http_client.h),
// loaded by the program on its first request (store/remote/curl_module.h).
// The I/O thread: a loop of curl_multi_perform / curl_multi_poll, woken by
// curl_multi_wakeup when a request starts or is cancelled. Sections:
// response parsing (header and body callbacks), the verdict on a finished
// attempt (done, retry, redirect, fail), the easy handle's options, the loop,
// the module's entry point.
#include "store/remote/curl_module.h"

#include <curl/curl.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <deque>
#include <future>
#include <mutex>
#include <random>
#include <thread>

#include "store/remote/url.h"

namespace lw {
namespace {

using Clock = std::chrono::steady_clock;

// The program's counters (store/remote/remote_counters.h), set by the entry point.
const CurlModuleHost* g_host = nullptr;

namespace remote_count {
void request() { g_host->request(); }
void bytes(uint64_t n) { g_host->bytes(n); }
void retry() { g_host->retry(); }
void cancelled() { g_host->cancelled(); }
void in_flight(uint64_t now) { g_host->in_flight(now); }
}  // namespace remote_count

struct Transfer {
  RangeRequest req;
  std::promise<RangeResponse> promise;
  std::shared_future<RangeResponse> future = promise.get_future().share();
  std::atomic<bool> cancelled{false};

  // Where the request goes now, after redirects.
  std::string url_now;
  bool left_origin = false;
  int redirects = 0, attempt = 0;
  Clock::time_point not_before{};

  // The attempt in flight.
  CURL* easy = nullptr;
  curl_slist* header_list = nullptr;
  char errbuf[CURL_ERROR_SIZE] = {};
  long status = 0;
  std::string content_range, etag, retry_after;
  std::vector<uint8_t> body;
  bool ignored_range = false, overflow = false;

  uint64_t body_limit() const { return req.suffix ? req.suffix : req.last - req.first + 1; }
  void reset_response() {
    status = 0;
    content_range.clear();
    etag.clear();
    retry_after.clear();
    body.clear();
    ignored_range = overflow = false;
    errbuf[0] = 0;
  }
};

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == '\n' || s.back() == ' ' || s.back() == '\t')) s.pop_back();
  size_t b = 0;
  while (b < s.size() && (s[b] == ' ' || s[b] == '\t')) ++b;
  return s.substr(b);
}

bool starts_with_nocase(const std::string& s, const char* prefix) {
  const size_t n = std::strlen(prefix);
  if (s.size() < n) return false;
  for (size_t i = 0; i < n; ++i)
    if (std::tolower(static_cast<unsigned char>(s[i])) != prefix[i]) return false;
  return true;
}

// --- Response parsing ---

size_t on_header(char* data, size_t size, size_t count, void* user) {
  Transfer& t = *static_cast<Transfer*>(user);
  const std::string line(data, size * count);
  if (starts_with_nocase(line, "http/")) {  // a new response (after a 100, say)
    t.reset_response();
    const size_t sp = line.find(' ');
    if (sp != std::string::npos) t.status = std::atol(line.c_str() + sp + 1);
  } else if (starts_with_nocase(line, "content-range:")) {
    t.content_range = trim(line.substr(14));
  } else if (starts_with_nocase(line, "etag:")) {
    t.etag = trim(line.substr(5));
  } else if (starts_with_nocase(line, "retry-after:")) {
    t.retry_after = trim(line.substr(12));
  }
  return size * count;
}

size_t on_body(char* data, size_t size, size_t count, void* user) {
  Transfer& t = *static_cast<Transfer*>(user);
  const size_t n = size * count;
  if (t.cancelled.load(std::memory_order_relaxed)) return 0;
  if (t.status == 200) {  // the whole file instead of a range: stop at once
    t.ignored_range = true;
    return 0;
  }
  if (t.status != 206) return n;  // an error page: not kept
  if (t.body.size() + n > t.body_limit()) {
    t.overflow = true;
    return 0;
  }
  t.body.insert(t.body.end(), data, data + n);
  return n;
}

// "bytes a-b/total" -> a, b, total; false for "*" or anything else.
bool parse_content_range(const std::string& s, uint64_t* a, uint64_t* b, uint64_t* total) {
  unsigned long long x = 0, y = 0, z = 0;
  char tail = 0;
  if (std::sscanf(s.c_str(), "bytes %llu-%llu/%llu%c", &x, &y, &z, &tail) != 3) return false;
  if (y < x || y >= z) return false;
  *a = x;
  *b = y;
  *total = z;
  return true;
}

bool retryable_code(CURLcode c) {
  return c == CURLE_SEND_ERROR || c == CURLE_RECV_ERROR || c == CURLE_HTTP2 || c == CURLE_HTTP2_STREAM ||
         c == CURLE_PARTIAL_FILE || c == CURLE_GOT_NOTHING || c == CURLE_OPERATION_TIMEDOUT ||
         c == CURLE_SSL_CONNECT_ERROR;
}

std::string http_status_cause(long status) {
  switch (status) {
    case 401: return "HTTP 401 (authentication required)";
    case 403: return "HTTP 403 (access denied)";
    case 404: return "HTTP 404 (not found)";
    case 410: return "HTTP 410 (gone)";
    case 416: return "HTTP 416 (range not satisfiable: the file is empty or shorter than it was)";
    default: return "HTTP " + std::to_string(status);
  }
}

std::string curl_cause(CURLcode code, const char* errbuf) {
  const std::string detail = errbuf[0] ? errbuf : curl_easy_strerror(code);
  switch (code) {
    case CURLE_PEER_FAILED_VERIFICATION:
      return "TLS: the server's certificate is not trusted (" + detail +
             "); pass --cacert FILE with its CA, or --insecure to skip verification";
    case CURLE_SSL_CACERT_BADFILE: return "TLS: cannot read the CA file (" + detail + ")";
    case CURLE_SSL_CONNECT_ERROR: return "TLS: " + detail;
    case CURLE_COULDNT_RESOLVE_HOST: return "cannot resolve the host (" + detail + ")";
    case CURLE_COULDNT_CONNECT: return "cannot connect (" + detail + ")";
    case CURLE_OPERATION_TIMEDOUT: return "timed out (" + detail + ")";
    case CURLE_UNSUPPORTED_PROTOCOL: return "unsupported protocol (" + detail + ")";
    default: return detail;
  }
}

std::string range_text(const RangeRequest& r) {
  return r.suffix ? "the last " + std::to_string(r.suffix) + " bytes"
                  : "bytes " + std::to_string(r.first) + "-" + std::to_string(r.last);
}

// --- The verdict on a finished attempt ---

enum class Next { kDone, kRetry, kRedirect };

struct Verdict {
  Next next = Next::kDone;
  RangeResponse response;
  long retry_after_ms = 0;
  std::string redirect_to;
};

// Retry-After is delay-seconds or an HTTP-date (RFC 9110 10.2.3); libcurl
// parses the dates. A day at most: the backoff cap applies after.
long retry_after_ms(const std::string& value) {
  constexpr double kDayMs = 86400e3;
  if (value.empty()) return 0;
  if (std::isdigit(static_cast<unsigned char>(value[0])))
    return static_cast<long>(std::min(std::strtod(value.c_str(), nullptr) * 1000, kDayMs));
  const time_t when = curl_getdate(value.c_str(), nullptr);
  if (when < 0) return 0;
  const double ms = std::difftime(when, std::time(nullptr)) * 1000;
  return ms > 0 ? static_cast<long>(std::min(ms, kDayMs)) : 0;
}

Verdict judge(Transfer& t, CURLcode code) {
  Verdict v;
  RangeResponse& r = v.response;
  const RangeRequest& q = t.req;
  const auto retry = [&](std::string cause) {
    v.next = Next::kRetry;
    r.error = std::move(cause);
    return v;
  };
  if (t.ignored_range) {
    r.error = "the server ignores Range requests (it answered " + range_text(q) +
              " with the whole file, HTTP 200); serve the store with byte ranges";
    return v;
  }
  if (t.overflow) return retry("the server sent more than the " + range_text(q) + " asked for");
  if (code != CURLE_OK) {
    if (retryable_code(code)) return retry(curl_cause(code, t.errbuf));
    r.error = curl_cause(code, t.errbuf);
    return v;
  }
  const long s = t.status;
  if (s >= 300 && s < 400 && s != 304) {
    char* location = nullptr;
    curl_easy_getinfo(t.easy, CURLINFO_REDIRECT_URL, &location);
    if (!location) {
      r.error = "HTTP " + std::to_string(s) + " without a Location";
      return v;
    }
    v.next = Next::kRedirect;
    v.redirect_to = location;
    return v;
  }
  if (s == 412) {
    r.changed = true;
    r.error = "changed on the server since it was opened (its ETag no longer matches); open it again";
    return v;
  }
  if (s == 429 || (s >= 500 && s < 600)) {
    v.retry_after_ms = retry_after_ms(t.retry_after);
    return retry(http_status_cause(s));
  }
  if (s != 206) {
    r.error = http_status_cause(s);
    return v;
  }
  uint64_t a = 0, b = 0, total = 0;
  if (!parse_content_range(t.content_range, &a, &b, &total)) {
    r.error = "the server answered " + range_text(q) + " with Content-Range \"" + t.content_range + "\"";
    return v;
  }
  bool matches = q.suffix ? b == total - 1 && a == total - std::min(q.suffix, total)
                          : a == q.first && b == q.last;
  if (q.known_size && total != q.known_size) {
    r.changed = true;
    r.error = "changed on the server since it was opened (now " + std::to_string(total) + " bytes, was " +
              std::to_string(q.known_size) + "); open it again";
    return v;
  }
  if (!matches) {
    r.error = "the server answered " + range_text(q) + " with Content-Range \"" + t.content_range + "\"";
    return v;
  }
  if (t.body.size() != b - a + 1)
    return retry("truncated response (" + std::to_string(t.body.size()) + " of " + std::to_string(b - a + 1) +
                 " bytes)");
  if (!q.if_match.empty() && !t.etag.empty() && t.etag != q.if_match) {
    r.changed = true;
    r.error = "changed on the server since it was opened (another ETag); open it again";
    return v;
  }
  r.first = a;
  r.total = total;
  r.etag = t.etag;
  r.body = std::make_shared<const std::vector<uint8_t>>(std::move(t.body));
  return v;
}

// --- The easy handle ---

void set_up(Transfer& t) {
  const RangeRequest& q = t.req;
  const RequestOptions& o = q.options;
  CURL* e = curl_easy_init();
  t.easy = e;
  t.reset_response();
  curl_easy_setopt(e, CURLOPT_URL, t.url_now.c_str());
  curl_easy_setopt(e, CURLOPT_PRIVATE, &t);
  curl_easy_setopt(e, CURLOPT_NOSIGNAL, 1L);
  curl_easy_setopt(e, CURLOPT_PROTOCOLS_STR, "http,https");
  curl_easy_setopt(e, CURLOPT_FOLLOWLOCATION, 0L);  // followed in judge(), credentials stay home
  curl_easy_setopt(e, CURLOPT_USERAGENT, "lenswave/0.1");
  curl_easy_setopt(e, CURLOPT_ERRORBUFFER, t.errbuf);
  curl_easy_setopt(e, CURLOPT_HEADERFUNCTION, on_header);
  curl_easy_setopt(e, CURLOPT_HEADERDATA, &t);
  curl_easy_setopt(e, CURLOPT_WRITEFUNCTION, on_body);
  curl_easy_setopt(e, CURLOPT_WRITEDATA, &t);
  const std::string range = q.suffix ? "-" + std::to_string(q.suffix)
                                     : std::to_string(q.first) + "-" + std::to_string(q.last);
  curl_easy_setopt(e, CURLOPT_RANGE, range.c_str());  // copied by libcurl
  const bool https = starts_with_nocase(t.url_now, "https:");
  curl_easy_setopt(e, CURLOPT_HTTP_VERSION,
                   https ? CURL_HTTP_VERSION_2TLS
                         : o.http2_prior_knowledge ? CURL_HTTP_VERSION_2_PRIOR_KNOWLEDGE : CURL_HTTP_VERSION_1_1);
  if (!https && o.http2_prior_knowledge) {
    // Debian's libcurl 7.88.1 fails ("Error in the HTTP2 framing layer")
    // every second stream on an h2c prior-knowledge connection, one after
    // the other or multiplexed: a connection per request there.
    curl_easy_setopt(e, CURLOPT_FORBID_REUSE, 1L);
  } else if (https) {
    // A stream on an HTTP/2 connection beats a new connection; plain http
    // is HTTP/1.1, where waiting to learn that costs a round trip.
    curl_easy_setopt(e, CURLOPT_PIPEWAIT, 1L);
  }
  curl_easy_setopt(e, CURLOPT_CONNECTTIMEOUT_MS, o.connect_timeout_ms);
  curl_easy_setopt(e, CURLOPT_LOW_SPEED_LIMIT, o.low_speed_bytes);
  curl_easy_setopt(e, CURLOPT_LOW_SPEED_TIME, o.low_speed_seconds);
  if (!o.cacert.empty()) curl_easy_setopt(e, CURLOPT_CAINFO, o.cacert.c_str());
  curl_easy_setopt(e, CURLOPT_SSL_VERIFYPEER, o.insecure ? 0L : 1L);
  curl_easy_setopt(e, CURLOPT_SSL_VERIFYHOST, o.insecure ? 0L : 2L);
  curl_slist* h = nullptr;
  if (!q.if_match.empty()) h = curl_slist_append(h, ("If-Match: " + q.if_match).c_str());
  if (!t.left_origin) {
    for (const std::string& header : o.headers) h = curl_slist_append(h, header.c_str());
    if (q.aws) {
      // Debian's libcurl 7.88 does not send x-amz-content-sha256, which S3
      // requires; given one, it signs the request with its value as the
      // payload hash (tests/store/remote/s3_sigv4_test.cpp checks that).
      h = curl_slist_append(h, "x-amz-content-sha256: UNSIGNED-PAYLOAD");
      if (!q.aws->session_token.empty())
        h = curl_slist_append(h, ("x-amz-security-token: " + q.aws->session_token).c_str());
      const std::string sigv4 = "aws:amz:" + q.aws->region + ":s3";
      curl_easy_setopt(e, CURLOPT_AWS_SIGV4, sigv4.c_str());
      const std::string userpwd = q.aws->access_key + ":" + q.aws->secret_key;
      curl_easy_setopt(e, CURLOPT_USERPWD, userpwd.c_str());
    }
  }
  t.header_list = h;
  curl_easy_setopt(e, CURLOPT_HTTPHEADER, h);
}

void tear_down(Transfer& t) {
  if (t.easy) curl_easy_cleanup(t.easy);
  t.easy = nullptr;
  curl_slist_free_all(t.header_list);
  t.header_list = nullptr;
}

// --- The loop ---

class IoThread {
 public:
  IoThread() {
    curl_global_init(CURL_GLOBAL_DEFAULT);
    multi_ = curl_multi_init();
    curl_multi_setopt(multi_, CURLMOPT_PIPELINING, CURLPIPE_MULTIPLEX);
    std::thread([this] { run(); }).detach();  // lives as long as the process
  }

  void start(std::shared_ptr<Transfer> t) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      incoming_.push_back(std::move(t));
    }
    curl_multi_wakeup(multi_);
  }
  void wake() { curl_multi_wakeup(multi_); }

 private:
  void run() {
    std::mt19937 rng(std::random_device{}());
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        for (auto& t : incoming_) waiting_.push_back(std::move(t));
        incoming_.clear();
      }
      // Cancelled: out, before they cost a connection.
      const auto drop_cancelled = [](std::deque<std::shared_ptr<Transfer>>& q) {
        q.erase(std::remove_if(q.begin(), q.end(),
                               [](const std::shared_ptr<Transfer>& t) {
                                 if (!t->cancelled.load()) return false;
                                 remote_count::cancelled();
                                 return true;
                               }),
                q.end());
      };
      drop_cancelled(waiting_);
      for (auto it = active_.begin(); it != active_.end();) {
        if ((*it)->cancelled.load()) {
          remote_count::cancelled();
          curl_multi_remove_handle(multi_, (*it)->easy);
          tear_down(**it);
          it = active_.erase(it);
        } else {
          ++it;
        }
      }
      // Start what may start: not before its backoff, within the cap.
      const Clock::time_point now = Clock::now();
      long wait_ms = 1000;
      for (auto it = waiting_.begin(); it != waiting_.end();) {
        Transfer& t = **it;
        const int cap = std::max(1, t.req.options.max_total_connections);
        if (t.not_before > now) {
          wait_ms = std::min<long>(
              wait_ms, std::chrono::duration_cast<std::chrono::milliseconds>(t.not_before - now).count() + 1);
          ++it;
          continue;
        }
        if (static_cast<int>(active_.size()) >= cap) break;
        curl_multi_setopt(multi_, CURLMOPT_MAX_HOST_CONNECTIONS, static_cast<long>(t.req.options.max_host_connections));
        curl_multi_setopt(multi_, CURLMOPT_MAX_TOTAL_CONNECTIONS, static_cast<long>(cap));
        set_up(t);
        curl_multi_add_handle(multi_, t.easy);
        remote_count::request();
        active_.push_back(*it);
        it = waiting_.erase(it);
      }
      remote_count::in_flight(active_.size());
      int running = 0;
      curl_multi_perform(multi_, &running);
      int left = 0;
      bool finished = false;
      while (CURLMsg* m = curl_multi_info_read(multi_, &left)) {
        if (m->msg != CURLMSG_DONE) continue;
        Transfer* raw = nullptr;
        curl_easy_getinfo(m->easy_handle, CURLINFO_PRIVATE, &raw);
        const CURLcode code = m->data.result;
        auto it = std::find_if(active_.begin(), active_.end(), [&](const auto& p) { return p.get() == raw; });
        if (it == active_.end()) continue;
        std::shared_ptr<Transfer> t = *it;
        active_.erase(it);
        curl_multi_remove_handle(multi_, t->easy);
        finish(t, code, rng);
        finished = true;
      }
      // A finished request frees a slot and may have queued a retry or a
      // redirect: start those now, not after the poll's timeout.
      if (!finished) curl_multi_poll(multi_, nullptr, 0, static_cast<int>(std::max(1L, wait_ms)), nullptr);
    }
  }

  void finish(const std::shared_ptr<Transfer>& t, CURLcode code, std::mt19937& rng) {
    if (t->cancelled.load()) {
      remote_count::cancelled();
      tear_down(*t);
      return;
    }
    remote_count::bytes(t->body.size());
    Verdict v = judge(*t, code);
    tear_down(*t);
    const RequestOptions& o = t->req.options;
    if (v.next == Next::kRedirect && t->redirects < 5) {
      ++t->redirects;
      if (url_origin(v.redirect_to) != url_origin(t->req.url)) t->left_origin = true;
      t->url_now = v.redirect_to;
      waiting_.push_front(t);
      return;
    }
    if (v.next == Next::kRedirect) v.response.error = "too many redirects";
    if (v.next == Next::kRetry && t->attempt + 1 < std::max(1, o.tries)) {
      // Exponential backoff with full jitter in [base/2, base], at least
      // Retry-After, never past the cap.
      const long base = std::min<long>(o.backoff_max_ms, static_cast<long>(o.backoff_min_ms) << std::min(t->attempt, 20));
      long delay = std::uniform_int_distribution<long>(base / 2, std::max(base / 2, base))(rng);
      delay = std::min<long>(o.backoff_max_ms, std::max(delay, v.retry_after_ms));
      ++t->attempt;
      t->not_before = Clock::now() + std::chrono::milliseconds(delay);
      remote_count::retry();
      waiting_.push_back(t);
      return;
    }
    if (v.next == Next::kRetry && o.tries > 1)
      v.response.error += " (after " + std::to_string(t->attempt + 1) + " tries)";
    t->promise.set_value(std::move(v.response));
  }

  CURLM* multi_ = nullptr;
  std::mutex mutex_;
  std::vector<std::shared_ptr<Transfer>> incoming_;
  std::deque<std::shared_ptr<Transfer>> waiting_;  // new, redirected, or backing off
  std::vector<std::shared_ptr<Transfer>> active_;  // added to the multi handle
};

IoThread& io_thread() {
  static IoThread* thread = new IoThread;  // never destroyed: its thread may run until exit
  return *thread;
}

class CurlRangeFetch : public RangeFetch {
 public:
  explicit CurlRangeFetch(std::shared_ptr<Transfer> t) : transfer_(std::move(t)) {}
  ~CurlRangeFetch() override {
    if (transfer_->future.wait_for(std::chrono::seconds(0)) != std::future_status::ready) {
      transfer_->cancelled = true;
      io_thread().wake();
    }
  }
  const RangeResponse& wait() const override { return transfer_->future.get(); }

 private:
  std::shared_ptr<Transfer> transfer_;
};

std::shared_ptr<RangeFetch> curl_fetch_range(RangeRequest request) {
  auto t = std::make_shared<Transfer>();
  t->url_now = request.url;
  t->req = std::move(request);
  io_thread().start(t);
  return std::make_shared<CurlRangeFetch>(std::move(t));
}

}  // namespace
}  // namespace lw

extern "C" __attribute__((visibility("default"))) const lw::CurlModule* lenswave_curl_module(
    const lw::CurlModuleHost* host) {
  static const lw::CurlModule module{lw::curl_fetch_range};
  lw::g_host = host;
  return &module;
}
