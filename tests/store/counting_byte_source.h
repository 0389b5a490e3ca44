// A ByteSource that counts what a reader asks of it: ranges, bytes, the
// lowest offset, vectored calls. For the tests of what opening and reading
// a store cost (a remote source pays per request).
#pragma once
#include <algorithm>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "store/byte_source.h"

namespace lw::test {

// Counts what a reader asks of its source.
class CountingByteSource : public ByteSource {
 public:
  explicit CountingByteSource(std::shared_ptr<const ByteSource> inner) : inner_(std::move(inner)) {}
  const std::string& name() const override { return inner_->name(); }
  uint64_t size() const override { return inner_->size(); }
  size_t read_at(uint64_t offset, size_t n, void* dst) const override {
    note(offset, n);
    return inner_->read_at(offset, n, dst);
  }
  void read_ranges(const std::vector<ByteRange>& ranges) const override {
    {
      std::lock_guard<std::mutex> lock(mu_);
      ++vectored_;
    }
    for (const ByteRange& r : ranges) note(r.offset, r.size);
    inner_->read_ranges(ranges);
  }
  void reset() {
    std::lock_guard<std::mutex> lock(mu_);
    ranges_ = 0, bytes_ = 0, vectored_ = 0, lowest_ = ~0ull;
  }
  uint64_t ranges() const { return ranges_; }
  uint64_t bytes() const { return bytes_; }
  uint64_t lowest() const { return lowest_; }
  int vectored() const { return vectored_; }

 private:
  void note(uint64_t offset, size_t n) const {
    std::lock_guard<std::mutex> lock(mu_);
    ++ranges_;
    bytes_ += n;
    lowest_ = std::min(lowest_, offset);
  }
  std::shared_ptr<const ByteSource> inner_;
  mutable std::mutex mu_;
  mutable uint64_t ranges_ = 0, bytes_ = 0, lowest_ = ~0ull;
  mutable int vectored_ = 0;
};

}  // namespace lw::test
