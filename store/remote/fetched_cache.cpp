#include "store/remote/fetched_cache.h"

#include <cstring>

#include "store/remote/request_options.h"

namespace lw {

FetchedCache& FetchedCache::shared() {
  static FetchedCache cache(request_options().cache_bytes);
  return cache;
}

void FetchedCache::insert(const std::string& file, uint64_t first, std::shared_ptr<const std::vector<uint8_t>> bytes) {
  if (!bytes || bytes->empty() || bytes->size() > budget_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  Key key{file, first};
  auto it = spans_.find(key);
  if (it != spans_.end()) {
    if (it->second.bytes->size() >= bytes->size()) return;
    held_ -= it->second.bytes->size();
    lru_.erase(it->second.lru);
    spans_.erase(it);
  }
  lru_.push_front(key);
  held_ += bytes->size();
  spans_.emplace(std::move(key), Entry{std::move(bytes), lru_.begin()});
  while (held_ > budget_ && !lru_.empty()) {
    auto victim = spans_.find(lru_.back());
    held_ -= victim->second.bytes->size();
    spans_.erase(victim);
    lru_.pop_back();
  }
}

bool FetchedCache::copy_out(const std::string& file, uint64_t offset, size_t n, void* dst) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = spans_.upper_bound(Key{file, offset});
  // Spans of one file may overlap (planned by different batches): look at a
  // few that start at or before `offset`.
  for (int look = 0; look < 4 && it != spans_.begin(); ++look) {
    --it;
    if (it->first.first != file) break;
    const uint64_t first = it->first.second;
    const std::vector<uint8_t>& b = *it->second.bytes;
    if (offset >= first && offset + n <= first + b.size()) {
      std::memcpy(dst, b.data() + (offset - first), n);
      lru_.splice(lru_.begin(), lru_, it->second.lru);
      return true;
    }
  }
  return false;
}

size_t FetchedCache::bytes_held() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return held_;
}

void FetchedCache::clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  spans_.clear();
  lru_.clear();
  held_ = 0;
}

}  // namespace lw
