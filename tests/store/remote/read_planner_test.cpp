#include "store/remote/read_planner.h"

#include <gtest/gtest.h>

#include <random>

namespace lw {
namespace {

// Over random batches and limits: every needed byte is in exactly one
// request, requests are sorted, disjoint and at most max_request, and two
// neighbours are apart only when merging them would pass a limit.
TEST(ReadPlanner, CoversEveryRangeWithinTheLimits) {
  std::mt19937_64 rng(3);
  for (int round = 0; round < 2000; ++round) {
    const uint64_t gap = rng() % 300, max = 1 + rng() % 1000;
    std::vector<Span> need;
    const int n = static_cast<int>(rng() % 30);
    for (int i = 0; i < n; ++i) {
      const uint64_t a = rng() % 5000;
      need.push_back({a, a + rng() % (rng() % 4 == 0 ? 3000 : 200)});
    }
    const std::vector<Span> plan = plan_requests(need, gap, max);
    for (size_t i = 0; i < plan.size(); ++i) {
      EXPECT_GT(plan[i].size(), 0u);
      EXPECT_LE(plan[i].size(), max);
      if (i > 0) {
        EXPECT_LE(plan[i - 1].end, plan[i].first);
        const bool could_merge = plan[i].first <= plan[i - 1].end + gap && plan[i].end - plan[i - 1].first <= max;
        EXPECT_FALSE(could_merge) << "round " << round;
      }
    }
    for (const Span& s : need)
      for (uint64_t b = s.first; b < s.end; ++b) {
        int holders = 0;
        for (const Span& p : plan) holders += b >= p.first && b < p.end;
        ASSERT_EQ(holders, 1) << "byte " << b << " round " << round;
      }
  }
}

TEST(ReadPlanner, MergesGapsUpToTheLimit) {
  const std::vector<Span> plan = plan_requests({{1000, 1100}, {0, 100}, {300, 400}, {50, 80}}, 200, 1 << 20);
  ASSERT_EQ(plan.size(), 2u);
  EXPECT_EQ(plan[0].first, 0u);
  EXPECT_EQ(plan[0].end, 400u);
  EXPECT_EQ(plan[1].first, 1000u);
  EXPECT_EQ(plan[1].end, 1100u);
  const std::vector<Span> split = plan_requests({{0, 2500}}, 0, 1000);
  ASSERT_EQ(split.size(), 3u);
  EXPECT_EQ(split[2].first, 2000u);
  EXPECT_EQ(split[2].end, 2500u);
}

}  // namespace
}  // namespace lw
