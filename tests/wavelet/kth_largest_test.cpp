// KthLargest against keep_fraction_threshold's nth_element on the whole set:
// random sizes and ranks, heavy ties (zeros, a few repeated values),
// infinities, tiny and huge magnitudes, and collect limits that force every
// number of radix passes.
#include "wavelet/kth_largest.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include "wavelet/compression.h"

namespace lw {
namespace {

double select(const std::vector<double>& v, long long k, size_t limit, int* passes = nullptr) {
  KthLargest sel(static_cast<long long>(v.size()), k, limit);
  while (!sel.done()) {
    sel.begin_pass();
    for (double m : v) sel.add(m);
    sel.end_pass();
  }
  if (passes) *passes = sel.passes();
  return sel.value();
}

std::vector<double> random_magnitudes(std::mt19937& rng, int n) {
  std::uniform_int_distribution<int> kind(0, 5);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> pool = {0.0, 1.0, 0.5, 3.25};  // repeated values: ties at the threshold
  std::vector<double> v(n);
  for (double& m : v) switch (kind(rng)) {
      case 0: m = 0; break;
      case 1: m = pool[rng() % pool.size()]; break;
      case 2: m = std::numeric_limits<double>::infinity(); break;
      case 3: m = std::ldexp(u(rng), static_cast<int>(rng() % 200) - 100); break;
      case 4: m = static_cast<float>(u(rng) * 1000); break;  // float-valued, as compress's
      default: m = u(rng); break;
    }
  return v;
}

TEST(KthLargest, EqualsNthElementOverRandomSetsRanksAndLimits) {
  std::mt19937 rng(20);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 3000);
    const std::vector<double> v = random_magnitudes(rng, n);
    const long long k = 1 + static_cast<long long>(rng() % n);
    std::vector<double> sorted = v;
    std::nth_element(sorted.begin(), sorted.begin() + (k - 1), sorted.end(), std::greater<double>());
    for (size_t limit : {size_t{1}, size_t{7}, size_t{100}, size_t{1} << 22}) {
      SCOPED_TRACE(testing::Message() << "trial " << trial << " n " << n << " k " << k << " limit " << limit);
      EXPECT_EQ(select(v, k, limit), sorted[k - 1]);
    }
    // The fraction form, as compress asks it.
    const double fraction = std::uniform_real_distribution<double>(0.001, 1)(rng);
    const long long keep = static_cast<long long>(std::ceil(fraction * n));
    if (keep >= 1) {
      EXPECT_EQ(select(v, keep, 50), keep_fraction_threshold(v, fraction));
    }
  }
}

TEST(KthLargest, AllEqualNeedsEveryPassWithoutCollecting) {
  const std::vector<double> v(1000, 0.75);
  int passes = 0;
  EXPECT_EQ(select(v, 500, 1, &passes), 0.75);
  EXPECT_EQ(passes, 4);  // 16 bits a pass, never few enough to collect
  EXPECT_EQ(select(v, 1000, 1u << 22, &passes), 0.75);
  EXPECT_EQ(passes, 1);  // collected at once
}

TEST(KthLargest, AStreamThatChangesBetweenPassesIsAnError) {
  KthLargest sel(3, 2, 1);
  sel.begin_pass();
  for (double m : {1.0, 2.0, 3.0}) sel.add(m);
  sel.end_pass();
  sel.begin_pass();
  sel.add(1.0);  // the k-th value's bucket lost its member
  EXPECT_THROW(sel.end_pass(), std::logic_error);
  EXPECT_THROW(KthLargest(3, 0), std::invalid_argument);
  EXPECT_THROW(KthLargest(3, 4), std::invalid_argument);
}

}  // namespace
}  // namespace lw
