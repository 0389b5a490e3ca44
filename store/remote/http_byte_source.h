// A store behind a URL: http://, https://, or s3://bucket/key (signed with
// SigV4 from the usual AWS environment variables, or unsigned without them;
// a presigned S3 URL is a plain https URL).
//
// Opening costs one request: a suffix range (Range: bytes=-N, N from
// RequestOptions::open_tail_bytes) whose 206 gives the size (Content-Range)
// and the ETag, and whose bytes are kept: the trailer and, for a small
// store, the whole index or file are read from them with no request.
// read_ranges() is the read planner: it serves what the kept tail, the
// fetched-byte cache or a request already in flight hold, merges the rest
// (plan_requests) and sends it as one wave. Every request after the open
// sends If-Match with the ETag, so a file replaced under a reader fails with
// "changed on the server" (SourceChangedError) and is never mixed.
#pragma once
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "common/io_error.h"
#include "store/byte_source.h"
#include "store/remote/http_client.h"
#include "store/remote/read_planner.h"
#include "store/remote/request_options.h"

namespace lw {

class HttpByteSource : public ByteSource {
 public:
  // Throws IoError naming the (masked) URL: not found, denied, TLS, the
  // server ignores ranges, a bad Content-Range, a URL it cannot read.
  explicit HttpByteSource(const std::string& location, RequestOptions options = request_options());
  ~HttpByteSource() override;

  const std::string& name() const override { return shown_; }
  uint64_t size() const override { return size_; }
  size_t read_at(uint64_t offset, size_t n, void* dst) const override;
  void read_ranges(const std::vector<ByteRange>& ranges) const override;

  const std::string& etag() const { return etag_; }

 private:
  struct InFlight {
    uint64_t end = 0;
    std::weak_ptr<RangeFetch> fetch;
  };
  RangeRequest request_for(uint64_t first, uint64_t end) const;
  [[noreturn]] void fail(const RangeResponse& r) const;
  bool serve_locally(const ByteRange& r) const;

  std::string url_, shown_, cache_key_;
  std::shared_ptr<const AwsSigning> aws_;
  RequestOptions options_;
  uint64_t size_ = 0;
  std::string etag_;
  uint64_t tail_first_ = 0;
  std::shared_ptr<const std::vector<uint8_t>> tail_;  // bytes [tail_first_, size_)
  mutable std::mutex mutex_;
  mutable std::multimap<uint64_t, InFlight> in_flight_;  // requests this source has in flight, by first byte
};

}  // namespace lw
