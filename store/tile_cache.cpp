#include "store/tile_cache.h"

#include <algorithm>
#include <cstdint>

namespace lw {

namespace {
// splitmix64's finaliser: spreads neighbouring tiles over shards and buckets.
uint64_t mix(uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ull;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebull;
  x ^= x >> 31;
  return x;
}
}  // namespace

size_t TileKeyHash::operator()(const TileKey& k) const {
  uint64_t h = mix(static_cast<uint32_t>(k.part));
  h = mix(h ^ static_cast<uint32_t>(k.tx));
  h = mix(h ^ static_cast<uint32_t>(k.ty));
  h = mix(h ^ static_cast<uint32_t>(k.channel));
  return static_cast<size_t>(h);
}

TileCache::TileCache(size_t byte_budget, int shards)
    : budget_(byte_budget),
      shard_count_(std::max(1, shards)),
      shard_budget_(byte_budget / static_cast<size_t>(shard_count_)),
      shards_(std::make_unique<Shard[]>(static_cast<size_t>(shard_count_))) {}

TileCache::Shard& TileCache::shard_of(const TileKey& key) {
  // Another mix so the shard does not follow the map's bucket (hash % buckets).
  return shards_[mix(TileKeyHash()(key) + 0x9e3779b97f4a7c15ull) % static_cast<uint64_t>(shard_count_)];
}

void TileCache::unlink(Shard& shard, std::list<Entry>::iterator it, std::list<Entry>* released) {
  shard.bytes -= it->bytes;
  bytes_.fetch_sub(it->bytes, std::memory_order_relaxed);
  entries_.fetch_sub(1, std::memory_order_relaxed);
  shard.index.erase(it->key);
  released->splice(released->end(), shard.lru, it);
}

std::shared_ptr<const void> TileCache::lookup_erased(const TileKey& key, std::type_index type) {
  Shard& s = shard_of(key);
  std::lock_guard<std::mutex> lock(s.mu);
  const auto found = s.index.find(key);
  if (found == s.index.end() || found->second->type != type) {
    misses_.fetch_add(1, std::memory_order_relaxed);
    return nullptr;
  }
  hits_.fetch_add(1, std::memory_order_relaxed);
  s.lru.splice(s.lru.begin(), s.lru, found->second);
  return found->second->value;
}

void TileCache::insert_erased(const TileKey& key, std::shared_ptr<const void> value, std::type_index type,
                              size_t bytes) {
  Shard& s = shard_of(key);
  // Replaced and evicted tiles are freed after the lock is released:
  // freeing a large tile should not hold up the shard's readers.
  std::list<Entry> released;
  {
    std::lock_guard<std::mutex> lock(s.mu);
    const auto found = s.index.find(key);
    if (found != s.index.end()) unlink(s, found->second, &released);
    s.lru.push_front(Entry{key, std::move(value), type, bytes});
    s.index.emplace(key, s.lru.begin());
    s.bytes += bytes;
    bytes_.fetch_add(bytes, std::memory_order_relaxed);
    entries_.fetch_add(1, std::memory_order_relaxed);
    while (s.bytes > shard_budget_ && s.lru.size() > 1) unlink(s, std::prev(s.lru.end()), &released);
  }
}

void TileCache::set_byte_budget(size_t byte_budget) {
  budget_ = byte_budget;
  shard_budget_ = byte_budget / static_cast<size_t>(shard_count_);
  std::list<Entry> released;  // freed outside the locks
  for (int i = 0; i < shard_count_; ++i) {
    Shard& s = shards_[i];
    std::lock_guard<std::mutex> lock(s.mu);
    while (s.bytes > shard_budget_ && s.lru.size() > 1) unlink(s, std::prev(s.lru.end()), &released);
  }
}

void TileCache::clear() {
  for (int i = 0; i < shard_count_; ++i) {
    Shard& s = shards_[i];
    std::list<Entry> released;  // destroyed after the lock, as in insert
    std::lock_guard<std::mutex> lock(s.mu);
    bytes_.fetch_sub(s.bytes, std::memory_order_relaxed);
    entries_.fetch_sub(s.lru.size(), std::memory_order_relaxed);
    s.index.clear();
    released.swap(s.lru);
    s.bytes = 0;
  }
}

void TileCache::reset_counters() {
  hits_.store(0, std::memory_order_relaxed);
  misses_.store(0, std::memory_order_relaxed);
}

}  // namespace lw
