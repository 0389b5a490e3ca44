// Grow-only per-thread scratch buffers for the line engines: touched once,
// then reused across lines, levels and calls (fresh pages are slow to first
// write on these machines). A caller owns a slot for the duration of one
// call and must not call anything that uses the same slot and type.
#pragma once
#include <cstddef>
#include <vector>

namespace lw {

template <class T>
T* thread_scratch(int slot, size_t count) {
  thread_local std::vector<T> buffers[4];
  std::vector<T>& b = buffers[slot];
  if (b.size() < count) b.resize(count);
  return b.data();
}

}  // namespace lw
