// A least-recently-used cache: O(log n) find, touch, insert and eviction
// (a map of list iterators, the list most recent first), bounded by a cost
// (bytes) or an entry count. Not thread-safe: the owner locks.
#pragma once
#include <cstddef>
#include <functional>
#include <list>
#include <map>
#include <utility>

namespace lw::viewer {

template <class Key, class Value>
class LruCache {
 public:
  // `capacity` in the units of `cost` (default: one per entry).
  explicit LruCache(size_t capacity, std::function<size_t(const Value&)> cost = [](const Value&) { return size_t(1); })
      : capacity_(capacity), cost_(std::move(cost)) {}

  // The value, now the most recent; nullptr if absent.
  const Value* find(const Key& k) {
    auto it = index_.find(k);
    if (it == index_.end()) return nullptr;
    order_.splice(order_.begin(), order_, it->second);
    return &it->second->second;
  }
  bool contains(const Key& k) const { return index_.count(k) != 0; }

  // Inserts or replaces, then evicts the least recent entries beyond the
  // capacity (never the one just inserted).
  void put(const Key& k, Value v) {
    auto it = index_.find(k);
    if (it != index_.end()) {
      used_ -= cost_(it->second->second);
      order_.erase(it->second);
      index_.erase(it);
    }
    used_ += cost_(v);
    order_.emplace_front(k, std::move(v));
    index_.emplace(k, order_.begin());
    while (used_ > capacity_ && order_.size() > 1) {
      used_ -= cost_(order_.back().second);
      index_.erase(order_.back().first);
      order_.pop_back();
    }
  }

  size_t size() const { return order_.size(); }
  size_t used() const { return used_; }

 private:
  using Entry = std::pair<Key, Value>;
  size_t capacity_, used_ = 0;
  std::function<size_t(const Value&)> cost_;
  std::list<Entry> order_;  // most recent first
  std::map<Key, typename std::list<Entry>::iterator> index_;
};

}  // namespace lw::viewer
