#include "viewer/lru_cache.h"

#include <gtest/gtest.h>

#include <string>

namespace lw::viewer {
namespace {

TEST(LruCache, EvictsTheLeastRecentlyUsedNotTheSmallestKey) {
  LruCache<int, std::string> c(3);
  c.put(1, "a");
  c.put(2, "b");
  c.put(3, "c");
  ASSERT_NE(c.find(1), nullptr);  // 1 is now the most recent
  c.put(4, "d");                  // evicts 2, the least recent (key order would evict 1)
  EXPECT_TRUE(c.contains(1));
  EXPECT_FALSE(c.contains(2));
  EXPECT_TRUE(c.contains(3));
  EXPECT_EQ(*c.find(4), "d");
  EXPECT_EQ(c.size(), 3u);
}

TEST(LruCache, BoundedByCostAndKeepsTheNewest) {
  LruCache<int, std::string> c(10, [](const std::string& s) { return s.size(); });
  c.put(1, "aaaa");
  c.put(2, "bbbb");
  c.put(1, "aaaaa");  // replaces, and 1 is the most recent
  EXPECT_EQ(c.used(), 9u);
  c.put(3, "cc");  // 11 > 10: 2 goes
  EXPECT_FALSE(c.contains(2));
  EXPECT_EQ(c.used(), 7u);
  c.put(4, std::string(50, 'x'));  // larger than the capacity: kept alone
  EXPECT_EQ(c.size(), 1u);
  EXPECT_TRUE(c.contains(4));
}

}  // namespace
}  // namespace lw::viewer
