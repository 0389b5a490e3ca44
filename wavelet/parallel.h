// A small persistent thread pool: threads are options, never part of the maths.
#pragma once
#include <functional>

namespace lw {

// Number of hardware threads (at least 1), or the environment's
// LENSWAVE_THREADS where set to a positive count: what "all cores" means
// for every pool (tests pin it to show that results do not depend on it).
int hardware_threads();

// Runs fn(begin, end) over [0, count) split into about `threads` contiguous
// chunks (threads <= 0: all cores), waiting for all. Small counts run inline.
void parallel_for(int count, int threads, const std::function<void(int, int)>& fn);

}  // namespace lw
