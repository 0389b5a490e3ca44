// Fetched bytes, kept in front of the decoded-tile cache: a window that
// overlaps the last one, a tile evicted from the decoded cache, a store
// reopened (same URL, same ETag) read them without a request. One cache for
// the process, keyed by the file's identity (URL and ETag: a replaced file
// has another ETag, so its bytes never mix with the old one's) and the
// offset of the fetched span; least recently used spans leave first.
#pragma once
#include <cstddef>
#include <cstdint>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace lw {

class FetchedCache {
 public:
  explicit FetchedCache(size_t budget_bytes) : budget_(budget_bytes) {}

  // The process's cache (its budget from request_options() at first use).
  static FetchedCache& shared();

  // Bytes [first, first + bytes->size()) of file `file`.
  void insert(const std::string& file, uint64_t first, std::shared_ptr<const std::vector<uint8_t>> bytes);
  // Copies [offset, offset + n) into dst if one span holds all of it.
  bool copy_out(const std::string& file, uint64_t offset, size_t n, void* dst);
  size_t bytes_held() const;
  void clear();

 private:
  using Key = std::pair<std::string, uint64_t>;
  struct Entry {
    std::shared_ptr<const std::vector<uint8_t>> bytes;
    std::list<Key>::iterator lru;
  };
  mutable std::mutex mutex_;
  size_t budget_, held_ = 0;
  std::map<Key, Entry> spans_;
  std::list<Key> lru_;  // front: most recent
};

}  // namespace lw
