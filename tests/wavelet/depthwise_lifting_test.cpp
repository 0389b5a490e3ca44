#include "wavelet/depthwise_lifting.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "wavelet/balanced_scheme.h"
#include "wavelet/balanced_transform.h"
#include "wavelet/sizing.h"

namespace lw {
namespace {

std::vector<int32_t> random_planes(std::ptrdiff_t size, int count, std::mt19937& rng, int range) {
  std::vector<int32_t> v(static_cast<size_t>(size) * count);
  std::uniform_int_distribution<int32_t> d(-range, range);
  for (int32_t& x : v) x = d(rng);
  return v;
}

// A group length for `levels` levels of s: m * 2^levels, m from the minimum up.
int random_count(const BalancedScheme& s, int levels, std::mt19937& rng) {
  return (std::max(1, s.level(levels).min_coarse) + static_cast<int>(rng() % 5)) << levels;
}

// Exact inverse over random plane sizes, strides, group lengths, depths and
// every filter set, and the same values as the 1D transform at each
// position; samples between planes (stride > size) are left alone.
TEST(DepthwiseLifting, ExactAndTheOneDimensionalTransformAtEveryPosition) {
  std::mt19937 rng(21);
  for (const FilterSet& f : filter_sets()) {
    const BalancedScheme& s = BalancedScheme::of(f);
    for (int t = 0; t < 6; ++t) {
      const int levels = 1 + static_cast<int>(rng() % 3);
      const int count = random_count(s, levels, rng);
      const std::ptrdiff_t size = 1 + static_cast<std::ptrdiff_t>(rng() % 9000);  // over the 4096-column chunks
      const std::ptrdiff_t stride = size + (rng() % 2 ? 0 : 1 + static_cast<std::ptrdiff_t>(rng() % 50));
      std::vector<int32_t> v = random_planes(stride, count, rng, 40000);
      const std::vector<int32_t> orig = v;
      depth_decompose(v.data(), stride, size, count, s, levels, 1 + static_cast<int>(rng() % 3));
      for (int z = 0; z < count; ++z)
        ASSERT_TRUE(std::equal(v.begin() + z * stride + size, v.begin() + (z + 1) * stride,
                               orig.begin() + z * stride + size)) << f.name << " between planes";
      for (std::ptrdiff_t x : {std::ptrdiff_t(0), size / 2, size - 1}) {
        std::vector<int32_t> line(count), got(count);
        for (int z = 0; z < count; ++z) line[z] = orig[z * stride + x], got[z] = v[z * stride + x];
        balanced_decompose_1d(line.data(), count, s, levels);
        ASSERT_EQ(got, line) << f.name << " count " << count << " L=" << levels << " x " << x;
      }
      depth_reconstruct(v.data(), stride, size, count, s, levels, 1 + static_cast<int>(rng() % 3));
      ASSERT_EQ(v, orig) << f.name << " count " << count << " L=" << levels << " size " << size << " stride " << stride;
    }
  }
}

// A slice comes back right from its cone alone: every other plane of the
// coefficients replaced by garbage changes nothing in it.
TEST(DepthwiseLifting, ASliceNeedsOnlyItsCone) {
  std::mt19937 rng(7);
  for (const FilterSet& f : filter_sets()) {
    const BalancedScheme& s = BalancedScheme::of(f);
    for (int t = 0; t < 4; ++t) {
      const int levels = 1 + static_cast<int>(rng() % 3);
      const int count = random_count(s, levels, rng);
      const std::ptrdiff_t size = 1 + static_cast<std::ptrdiff_t>(rng() % 300);
      const std::vector<int32_t> orig = random_planes(size, count, rng, 4000);
      std::vector<int32_t> coef = orig;
      depth_decompose(coef.data(), size, size, count, s, levels);
      const int z = static_cast<int>(rng() % count);
      const std::vector<int> cone = depth_cone(z, count, s, levels);
      ASSERT_FALSE(cone.empty());
      std::vector<int32_t> v = random_planes(size, count, rng, 1 << 20);
      for (int p : cone) std::copy_n(coef.begin() + p * size, size, v.begin() + p * size);
      depth_reconstruct(v.data(), size, size, count, s, levels);
      ASSERT_TRUE(std::equal(v.begin() + z * size, v.begin() + (z + 1) * size, orig.begin() + z * size))
          << f.name << " count " << count << " L=" << levels << " slice " << z;
    }
  }
}

// Haar's cone is one coefficient a level plus the coarse one: a slice read
// of a 2^L group decodes L + 1 planes.
TEST(DepthwiseLifting, HaarConeIsOnePlaneALevel) {
  const BalancedScheme& s = BalancedScheme::of(find_filter_set("haar"));
  for (int z = 0; z < 8; ++z) EXPECT_EQ(depth_cone(z, 8, s, 3).size(), 4u) << z;
  EXPECT_EQ(depth_cone(5, 8, s, 3), (std::vector<int>{0, 1, 3, 6}));
}

TEST(DepthwiseLifting, GroupsOfTwoToTheLevelsAndAShorterLastOne) {
  const BalancedScheme& s = BalancedScheme::of(find_filter_set("haar"));
  const std::vector<DepthGroup> g = depth_groups(30, 3, s);
  ASSERT_EQ(g.size(), 4u);
  EXPECT_EQ(g[0].first, 0);
  EXPECT_EQ(g[0].count, 8);
  EXPECT_EQ(g[0].levels, 3);
  EXPECT_EQ(g[3].first, 24);
  EXPECT_EQ(g[3].count, 6);
  EXPECT_EQ(g[3].levels, 1);  // 6 = 3 * 2
  EXPECT_EQ(depth_group(29, 29, 3, s).levels, 0);  // 5 slices: odd, per slice
}

}  // namespace
}  // namespace lw
