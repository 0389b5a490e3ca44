// Grow-only per-thread scratch buffers for the line engines: touched once,
// then reused across lines, levels and calls (fresh pages are slow to first
// write on these machines). A caller owns a slot for the duration of one
// call and must not call anything that uses the same slot and type.
#pragma once
#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

namespace lw {

template <class T>
T* thread_scratch(int slot, size_t count) {
  thread_local std::vector<T> buffers[4];
  std::vector<T>& b = buffers[slot];
  if (b.size() < count) b.resize(count);
  return b.data();
}

// A vector's allocator whose resize() leaves new samples unset, for
// buffers written whole before they are read: a decoder's tile (zeroing it
// first was a pass over every decoded coefficient, 5-7% of a whole-level
// reconstruct), a window's level buffers (which grow and shrink from level
// to level, and so were zeroed again on every growth: 5% of a window).
template <class T>
struct UninitializedAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = UninitializedAllocator<U>;
  };
  UninitializedAllocator() = default;
  template <class U>
  UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... A>
  void construct(U* p, A&&... a) {
    ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
  }
};

template <class T>
using UninitializedVector = std::vector<T, UninitializedAllocator<T>>;

}  // namespace lw
