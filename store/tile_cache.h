// Decoded tiles of one open store, shared by every thread reading it: an LRU
// cache under a byte budget. Keys are spread over shards, each with its own
// lock, list and map, so readers of different tiles rarely wait for each
// other; a hit is a hash lookup and a list splice.
//
// Values are shared_ptrs: a tile handed out stays valid after its eviction,
// so the budget bounds what the cache holds, not what callers still hold.
// Each shard keeps budget/shards bytes, except that the entry just inserted
// is always kept, so a tile larger than a shard's share still caches (alone).
#pragma once
#include <atomic>
#include <cstddef>
#include <list>
#include <memory>
#include <mutex>
#include <typeindex>
#include <unordered_map>

namespace lw {

struct TileKey {
  int part = 0, tx = 0, ty = 0, channel = 0;
  bool operator==(const TileKey& o) const {
    return part == o.part && tx == o.tx && ty == o.ty && channel == o.channel;
  }
};

struct TileKeyHash {
  size_t operator()(const TileKey& k) const;
};

class TileCache {
 public:
  explicit TileCache(size_t byte_budget, int shards = 16);
  TileCache(const TileCache&) = delete;
  TileCache& operator=(const TileCache&) = delete;

  // The tile under `key` (now the most recent of its shard), or null when
  // absent or cached as another type than T (counted as a miss).
  template <class T>
  std::shared_ptr<const T> lookup(const TileKey& key) {
    return std::static_pointer_cast<const T>(lookup_erased(key, typeid(T)));
  }
  // Caches `value` (replacing what `key` held), counting it as `bytes`, and
  // evicts its shard's least recent tiles down to the shard's budget.
  template <class T>
  void insert(const TileKey& key, std::shared_ptr<const T> value, size_t bytes) {
    insert_erased(key, std::move(value), typeid(T), bytes);
  }

  void clear();  // drops every tile; counters stay
  void reset_counters();

  size_t bytes() const { return bytes_.load(std::memory_order_relaxed); }
  size_t entries() const { return entries_.load(std::memory_order_relaxed); }
  size_t byte_budget() const { return budget_.load(std::memory_order_relaxed); }
  // A new budget (a command that learns from the store's header how much it
  // needs), evicting down to it now. Safe while other threads use the cache.
  void set_byte_budget(size_t byte_budget);
  int shards() const { return shard_count_; }
  long long hits() const { return hits_.load(std::memory_order_relaxed); }
  long long misses() const { return misses_.load(std::memory_order_relaxed); }

 private:
  struct Entry {
    TileKey key;
    std::shared_ptr<const void> value;
    std::type_index type;
    size_t bytes;
  };
  // Aligned apart so that two shards' locks do not share a cache line.
  struct alignas(64) Shard {
    std::mutex mu;
    std::list<Entry> lru;  // most recent first
    std::unordered_map<TileKey, std::list<Entry>::iterator, TileKeyHash> index;
    size_t bytes = 0;
  };

  std::shared_ptr<const void> lookup_erased(const TileKey& key, std::type_index type);
  void insert_erased(const TileKey& key, std::shared_ptr<const void> value, std::type_index type, size_t bytes);
  Shard& shard_of(const TileKey& key);
  // Takes `it` out of `shard` (whose lock is held) into *released.
  void unlink(Shard& shard, std::list<Entry>::iterator it, std::list<Entry>* released);

  std::atomic<size_t> budget_;
  int shard_count_;
  std::atomic<size_t> shard_budget_;
  std::unique_ptr<Shard[]> shards_;
  std::atomic<size_t> bytes_{0}, entries_{0};
  std::atomic<long long> hits_{0}, misses_{0};
};

}  // namespace lw
