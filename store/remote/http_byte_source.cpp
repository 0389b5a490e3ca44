#include "store/remote/http_byte_source.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "store/remote/fetched_cache.h"
#include "store/remote/remote_counters.h"
#include "store/remote/s3_location.h"
#include "store/remote/url.h"

namespace lw {

HttpByteSource::HttpByteSource(const std::string& location, RequestOptions options)
    : shown_(mask_url(location)), options_(std::move(options)) {
  if (location.compare(0, 5, "s3://") == 0 || location.compare(0, 5, "S3://") == 0) {
    try {
      S3Location s3 = resolve_s3_location(location);
      url_ = s3.url;
      aws_ = s3.aws;
    } catch (const std::invalid_argument& e) {
      throw IoError(shown_, e.what());
    }
  } else {
    url_ = location;
  }
  UrlParts parts;
  if (!parse_url(url_, &parts)) throw IoError(shown_, "not a URL Lenswave can read");
  // The open: one suffix range, its bytes kept.
  RangeRequest q;
  q.url = url_;
  q.shown_url = shown_;
  q.suffix = std::max<uint64_t>(options_.open_tail_bytes, 64);
  q.aws = aws_;
  q.options = options_;
  remote_count::wave();
  const std::shared_ptr<RangeFetch> open = fetch_range(std::move(q));
  const RangeResponse& r = open->wait();
  if (!r.error.empty()) throw IoError(shown_, r.error);
  size_ = r.total;
  tail_first_ = r.first;
  tail_ = r.body;
  // If-Match compares strongly: a weak ETag (W/"...") can only fail it.
  if (r.etag.compare(0, 2, "W/") != 0) etag_ = r.etag;
  cache_key_ = url_ + "\n" + r.etag + "\n" + std::to_string(size_);
}

HttpByteSource::~HttpByteSource() = default;

RangeRequest HttpByteSource::request_for(uint64_t first, uint64_t end) const {
  RangeRequest q;
  q.url = url_;
  q.shown_url = shown_;
  q.first = first;
  q.last = end - 1;
  q.known_size = size_;
  q.if_match = etag_;
  q.aws = aws_;
  q.options = options_;
  return q;
}

void HttpByteSource::fail(const RangeResponse& r) const {
  if (r.changed) throw SourceChangedError(shown_, r.error);
  throw IoError(shown_, r.error);
}

bool HttpByteSource::serve_locally(const ByteRange& r) const {
  if (r.offset >= tail_first_) {
    std::memcpy(r.dst, tail_->data() + (r.offset - tail_first_), r.size);
    return true;
  }
  return FetchedCache::shared().copy_out(cache_key_, r.offset, r.size, r.dst);
}

size_t HttpByteSource::read_at(uint64_t offset, size_t n, void* dst) const {
  if (offset >= size_) return 0;
  n = static_cast<size_t>(std::min<uint64_t>(n, size_ - offset));
  read_ranges({{offset, n, dst}});
  return n;
}

void HttpByteSource::read_ranges(const std::vector<ByteRange>& ranges) const {
  std::vector<const ByteRange*> missing;
  for (const ByteRange& r : ranges) {
    if (r.size == 0) continue;
    if (r.offset > size_ || r.size > size_ - r.offset)
      throw IoError(shown_, "truncated (" + std::to_string(r.size) + " bytes at " + std::to_string(r.offset) +
                                " run past the end of " + std::to_string(size_) + ")");
    if (serve_locally(r)) {
      remote_count::cache_hit();
      continue;
    }
    missing.push_back(&r);
  }
  if (missing.empty()) return;

  // Each missing range: a request in flight that holds it all, or a new one.
  struct Fetch {
    uint64_t first, end;
    std::shared_ptr<RangeFetch> fetch;
  };
  std::vector<Fetch> fetches;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = in_flight_.begin(); it != in_flight_.end();)
      it = it->second.fetch.expired() ? in_flight_.erase(it) : std::next(it);
    std::vector<Span> need;
    for (const ByteRange* r : missing) {
      bool attached = false;
      for (auto it = in_flight_.begin(); it != in_flight_.upper_bound(r->offset) && !attached; ++it)
        if (it->second.end >= r->offset + r->size)
          if (std::shared_ptr<RangeFetch> f = it->second.fetch.lock()) {
            fetches.push_back({it->first, it->second.end, std::move(f)});
            attached = true;
          }
      if (attached) {
        remote_count::cache_hit();
        continue;
      }
      // A small read (a header) brings its neighbourhood, up to the tail.
      const uint64_t end = std::max<uint64_t>(r->offset + r->size,
                                              std::min<uint64_t>(r->offset + options_.min_request_bytes, tail_first_));
      need.push_back({r->offset, end});
    }
    const std::vector<Span> plan = plan_requests(std::move(need), options_.merge_gap_bytes,
                                                 std::max<size_t>(options_.max_request_bytes, 1));
    if (!plan.empty()) remote_count::wave();
    for (const Span& s : plan) {
      std::shared_ptr<RangeFetch> f = fetch_range(request_for(s.first, s.end));
      in_flight_.emplace(s.first, InFlight{s.end, f});
      fetches.push_back({s.first, s.end, std::move(f)});
    }
  }
  // Wait for all; the first failure throws, and the requests only this call
  // needed are cancelled as `fetches` goes.
  std::sort(fetches.begin(), fetches.end(), [](const Fetch& a, const Fetch& b) { return a.first < b.first; });
  for (const Fetch& f : fetches) {
    const RangeResponse& r = f.fetch->wait();
    if (!r.error.empty()) fail(r);
    FetchedCache::shared().insert(cache_key_, f.first, r.body);
  }
  for (const ByteRange* r : missing) {
    const uint64_t end = r->offset + r->size;
    for (const Fetch& f : fetches) {
      const uint64_t a = std::max(r->offset, f.first), b = std::min(end, f.end);
      if (a >= b) continue;
      const std::vector<uint8_t>& body = *f.fetch->wait().body;
      std::memcpy(static_cast<uint8_t*>(r->dst) + (a - r->offset), body.data() + (a - f.first), b - a);
    }
  }
}

}  // namespace lw
