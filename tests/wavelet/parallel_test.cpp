#include "wavelet/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

namespace lw {
namespace {

TEST(Parallel, CoversTheRangeOnce) {
  for (int threads : {1, 2, 3, 8})
    for (int count : {0, 1, 5, 1000}) {
      std::vector<std::atomic<int>> hits(count);
      parallel_for(count, threads, [&](int b, int e) {
        for (int i = b; i < e; ++i) hits[i]++;
      });
      for (int i = 0; i < count; ++i) ASSERT_EQ(hits[i].load(), 1);
    }
}

TEST(Parallel, NestedCallsRunInlineAndErrorsPropagate) {
  std::atomic<int> total{0}, inner_calls{0}, elsewhere{0};
  parallel_for(4, 2, [&](int b, int e) {
    const std::thread::id outer = std::this_thread::get_id();
    parallel_for(10, 2, [&](int b2, int e2) {
      // Inline: one call, on the outer task's own thread, over the whole range.
      inner_calls++;
      if (std::this_thread::get_id() != outer || b2 != 0 || e2 != 10) elsewhere++;
      total += (e - b) * (e2 - b2);
    });
  });
  EXPECT_EQ(total.load(), 40);
  EXPECT_EQ(elsewhere.load(), 0);
  EXPECT_LE(inner_calls.load(), 4);  // one per outer chunk
  EXPECT_THROW(parallel_for(4, 2, [](int, int) { throw std::runtime_error("x"); }), std::runtime_error);
}

}  // namespace
}  // namespace lw
