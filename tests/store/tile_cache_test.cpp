#include "store/tile_cache.h"

#include <gtest/gtest.h>

#include <atomic>
#include <random>
#include <thread>
#include <vector>

namespace lw {
namespace {

using Tile = std::vector<int32_t>;

// A tile whose samples say which key it belongs to.
std::shared_ptr<const Tile> tile_for(const TileKey& k, size_t samples) {
  return std::make_shared<const Tile>(samples, k.part * 1000000 + k.ty * 10000 + k.tx * 10 + k.channel);
}

bool belongs_to(const Tile& t, const TileKey& k) {
  return !t.empty() && t[0] == k.part * 1000000 + k.ty * 10000 + k.tx * 10 + k.channel;
}

TEST(TileCacheTest, MissThenHit) {
  TileCache cache(1 << 20);
  const TileKey k{1, 2, 3, 0};
  EXPECT_EQ(cache.lookup<Tile>(k), nullptr);
  cache.insert(k, tile_for(k, 100), 400);
  const auto got = cache.lookup<Tile>(k);
  ASSERT_NE(got, nullptr);
  EXPECT_TRUE(belongs_to(*got, k));
  EXPECT_EQ(cache.lookup<Tile>(TileKey{1, 2, 3, 1}), nullptr);  // another channel
  EXPECT_EQ(cache.hits(), 1);
  EXPECT_EQ(cache.misses(), 2);
  EXPECT_EQ(cache.bytes(), 400u);
  EXPECT_EQ(cache.entries(), 1u);
  cache.reset_counters();
  EXPECT_EQ(cache.hits() + cache.misses(), 0);
}

TEST(TileCacheTest, EvictsTheLeastRecentFirst) {
  TileCache cache(300, 1);  // one shard: a plain LRU of three 100-byte tiles
  const TileKey a{0, 0, 0, 0}, b{0, 1, 0, 0}, c{0, 2, 0, 0}, d{0, 3, 0, 0}, e{0, 4, 0, 0};
  cache.insert(a, tile_for(a, 1), 100);
  cache.insert(b, tile_for(b, 1), 100);
  cache.insert(c, tile_for(c, 1), 100);
  ASSERT_NE(cache.lookup<Tile>(a), nullptr);  // a is now the most recent: b is the least
  cache.insert(d, tile_for(d, 1), 100);
  EXPECT_EQ(cache.lookup<Tile>(b), nullptr);
  EXPECT_NE(cache.lookup<Tile>(c), nullptr);  // order now a, d, c (least recent first)
  EXPECT_NE(cache.lookup<Tile>(a), nullptr);  // order d, c, a
  cache.insert(e, tile_for(e, 1), 100);
  EXPECT_EQ(cache.lookup<Tile>(d), nullptr);
  EXPECT_NE(cache.lookup<Tile>(c), nullptr);
  EXPECT_NE(cache.lookup<Tile>(a), nullptr);
  EXPECT_NE(cache.lookup<Tile>(e), nullptr);
  EXPECT_EQ(cache.bytes(), 300u);
}

TEST(TileCacheTest, ReinsertingReplacesAndRecountsBytes) {
  TileCache cache(1000, 1);
  const TileKey k{0, 0, 0, 0};
  cache.insert(k, tile_for(k, 1), 100);
  cache.insert(k, std::make_shared<const Tile>(5, 42), 250);
  EXPECT_EQ(cache.entries(), 1u);
  EXPECT_EQ(cache.bytes(), 250u);
  EXPECT_EQ((*cache.lookup<Tile>(k))[0], 42);
}

TEST(TileCacheTest, ATileOverTheShardBudgetIsKeptAlone) {
  TileCache cache(100, 1);
  const TileKey a{0, 0, 0, 0}, big{0, 1, 0, 0};
  cache.insert(a, tile_for(a, 1), 50);
  cache.insert(big, tile_for(big, 1), 500);
  EXPECT_EQ(cache.lookup<Tile>(a), nullptr);
  EXPECT_NE(cache.lookup<Tile>(big), nullptr);
  EXPECT_EQ(cache.bytes(), 500u);
  EXPECT_EQ(cache.entries(), 1u);
}

TEST(TileCacheTest, BudgetHoldsAcrossShards) {
  const size_t budget = 64 * 1024;
  TileCache cache(budget, 16);
  std::mt19937 rng(1);
  for (int i = 0; i < 5000; ++i) {
    const TileKey k{static_cast<int>(rng() % 3), static_cast<int>(rng() % 50), static_cast<int>(rng() % 50), 0};
    const size_t bytes = 1 + rng() % (budget / 16);  // each fits a shard's share
    cache.insert(k, tile_for(k, 1), bytes);
    ASSERT_LE(cache.bytes(), budget);
  }
  EXPECT_GT(cache.bytes(), budget / 4);  // and the cache is actually used
}

TEST(TileCacheTest, ValuesOutliveEvictionAndClear) {
  TileCache cache(100, 1);
  const TileKey a{0, 0, 0, 0}, b{0, 1, 0, 0};
  cache.insert(a, tile_for(a, 1000), 100);
  const auto held = cache.lookup<Tile>(a);
  cache.insert(b, tile_for(b, 1), 100);  // evicts a
  EXPECT_EQ(cache.lookup<Tile>(a), nullptr);
  EXPECT_TRUE(belongs_to(*held, a));
  cache.clear();
  EXPECT_EQ(cache.bytes(), 0u);
  EXPECT_EQ(cache.entries(), 0u);
  EXPECT_EQ(cache.lookup<Tile>(b), nullptr);
}

TEST(TileCacheTest, AnotherTypeUnderTheSameKeyIsAMiss) {
  TileCache cache(1 << 20);
  const TileKey k{0, 0, 0, 0};
  cache.insert(k, std::make_shared<const std::vector<float>>(4, 1.5f), 16);
  EXPECT_EQ(cache.lookup<Tile>(k), nullptr);
  ASSERT_NE(cache.lookup<std::vector<float>>(k), nullptr);
  EXPECT_EQ((*cache.lookup<std::vector<float>>(k))[0], 1.5f);
}

TEST(TileCacheTest, ConcurrentLookupsAndInserts) {
  const size_t budget = 200 * 64;  // about a third of the keys fit
  TileCache cache(budget, 16);
  constexpr int kThreads = 4, kOps = 20000;
  std::atomic<int> wrong{0};
  std::vector<std::thread> pool;
  for (int t = 0; t < kThreads; ++t)
    pool.emplace_back([&, t] {
      std::mt19937 rng(t);
      for (int i = 0; i < kOps; ++i) {
        const TileKey k{static_cast<int>(rng() % 2), static_cast<int>(rng() % 20), static_cast<int>(rng() % 15),
                        static_cast<int>(rng() % 2)};
        if (const auto hit = cache.lookup<Tile>(k)) {
          if (!belongs_to(*hit, k)) ++wrong;
        } else {
          cache.insert(k, tile_for(k, 16), 64);
        }
        if (i % 5000 == 4999 && t == 0) cache.clear();
      }
    });
  for (std::thread& t : pool) t.join();
  EXPECT_EQ(wrong, 0);
  EXPECT_EQ(cache.hits() + cache.misses(), static_cast<long long>(kThreads) * kOps);
  EXPECT_GT(cache.hits(), 0);
  EXPECT_LE(cache.bytes(), budget);
  EXPECT_EQ(cache.bytes(), cache.entries() * 64);
}

}  // namespace
}  // namespace lw
