// DroppedEnergyThreshold against a brute force over the sorted values:
// magnitudes k x 2^-s (small k, s), whose sums of squares a 64-bit integer
// holds exactly, so the reference decides every comparison exactly; heavy
// ties, zeros, infinities; the stream shuffled between passes; and wide
// random floats (subnormals to 1e30) against a long double reference.
#include "wavelet/dropped_energy_threshold.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace lw {
namespace {

const float kInf = std::numeric_limits<float>::infinity();

struct Picked {
  float tau;
  long long kept;
  int passes;
};

Picked pick(std::vector<float> v, double eps, std::mt19937& rng) {
  DroppedEnergyThreshold sel;
  sel.begin_pass();
  for (float m : v) sel.add(m);
  sel.end_pass();
  while (!sel.resolved(eps)) {
    std::shuffle(v.begin(), v.end(), rng);  // any order, the same multiset
    sel.begin_pass();
    for (float m : v) sel.add(m);
    sel.end_pass();
  }
  return {sel.threshold(eps), sel.kept(eps), sel.passes()};
}

// The reference: the smallest distinct value whose run, added to the
// energy below it, reaches eps^2 (exactly, in units of 2^-16).
Picked reference(std::vector<float> v, double eps) {
  std::sort(v.begin(), v.end());
  long long below = 0;
  for (size_t i = 0; i < v.size() && std::isfinite(v[i]);) {
    size_t j = i;
    long long run = 0;
    for (; j < v.size() && v[j] == v[i]; ++j) run += static_cast<long long>(std::ldexp(double(v[j]) * v[j], 16));
    if (std::ldexp(static_cast<double>(below + run), -16) >= eps * eps)
      return {v[i], static_cast<long long>(v.size() - i), 0};
    below += run;
    i = j;
  }
  return {kInf, static_cast<long long>(std::count(v.begin(), v.end(), kInf)), 0};
}

TEST(DroppedEnergyThreshold, MatchesTheSortedBruteForceExactly) {
  std::mt19937 rng(31);
  int inside = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 3000);
    std::vector<float> v(n);
    const int distinct = 1 + static_cast<int>(rng() % 4000);
    for (float& m : v) {
      const int kind = static_cast<int>(rng() % 10);
      if (kind == 0) m = 0;
      else if (kind == 1 && trial % 3) m = kInf;
      else m = std::ldexp(static_cast<float>(rng() % distinct % 4096), -static_cast<int>(rng() % 9));
    }
    double total = 0;
    for (float m : v)
      if (std::isfinite(m)) total += double(m) * m;
    // Targets from nothing to more than everything, many exactly at a run's edge.
    double eps;
    switch (trial % 4) {
      case 0: eps = 0; break;
      case 1: eps = std::sqrt(total) * 1.01 + 1; break;
      case 2: eps = std::sqrt(std::uniform_real_distribution<double>(0, total)(rng)); break;
      default: {
        std::vector<float> s = v;
        std::sort(s.begin(), s.end());
        double e = 0;
        for (size_t i = 0; i < s.size() / 2; ++i) e += double(s[i]) * s[i];
        eps = std::sqrt(e);  // eps^2 may round; the reference compares the same doubles
      }
    }
    const Picked want = reference(v, eps);
    const Picked got = pick(v, eps, rng);
    EXPECT_EQ(got.tau, want.tau) << "trial " << trial << " n " << n << " eps " << eps;
    EXPECT_EQ(got.kept, want.kept) << "trial " << trial;
    EXPECT_LE(got.passes, 2) << "trial " << trial;
    inside += std::isfinite(want.tau) && want.kept < n;
  }
  EXPECT_GE(inside, 100);  // most thresholds fell inside the values
}

TEST(DroppedEnergyThreshold, WideFloatsAgreeWithALongDoubleReference) {
  std::mt19937 rng(32);
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 5000);
    std::vector<float> v(n);
    for (float& m : v)
      m = rng() % 50 == 0 ? std::numeric_limits<float>::denorm_min() * static_cast<float>(rng() % 100)
                          : std::ldexp(std::uniform_real_distribution<float>(0.5f, 1)(rng), static_cast<int>(rng() % 100) - 20);
    std::vector<float> s = v;
    std::sort(s.begin(), s.end());
    long double total = 0;
    for (float m : s) total += static_cast<long double>(m) * m;
    const double eps = std::sqrt(static_cast<double>(total) * std::uniform_real_distribution<double>(0, 1)(rng));
    const Picked got = pick(v, eps, rng);
    // What goes (values < tau) stays under eps^2; with tau's run it would not.
    long double dropped = 0, with_run = 0;
    for (float m : s) {
      if (m < got.tau) dropped += static_cast<long double>(m) * m;
      if (m <= got.tau) with_run += static_cast<long double>(m) * m;
    }
    const long double eps2 = static_cast<long double>(eps) * eps;
    EXPECT_LT(dropped, eps2 * (1 + 1e-12L)) << trial;
    if (std::isfinite(got.tau)) {
      EXPECT_GE(with_run, eps2 * (1 - 1e-12L)) << trial;
    }
    EXPECT_EQ(got.kept, std::count_if(s.begin(), s.end(), [&](float m) { return m >= got.tau; })) << trial;
  }
}

TEST(DroppedEnergyThreshold, InfinitiesAlwaysStayAndAChangedStreamIsAnError) {
  std::mt19937 rng(33);
  const std::vector<float> v = {0, 1, 2, kInf, 3, kInf};
  Picked p = pick(v, 1e30, rng);  // everything finite can go
  EXPECT_EQ(p.tau, kInf);
  EXPECT_EQ(p.kept, 2);
  p = pick(v, 0, rng);  // nothing goes
  EXPECT_EQ(p.tau, 0);
  EXPECT_EQ(p.kept, 6);
  p = pick(v, 2, rng);  // 0 + 1 < 4, + 4 is not: 2 stays
  EXPECT_EQ(p.tau, 2);
  EXPECT_EQ(p.kept, 4);
  p = pick(v, 2.5, rng);  // 5 < 6.25, 14 is not: 3 stays
  EXPECT_EQ(p.tau, 3);
  EXPECT_EQ(p.kept, 3);
  p = pick(v, std::sqrt(5.0) * (1 + 1e-15), rng);  // just over 5: 2 goes too
  EXPECT_EQ(p.tau, 3);
  DroppedEnergyThreshold sel;
  sel.begin_pass();
  for (float m : v) sel.add(m);
  sel.end_pass();
  ASSERT_FALSE(sel.resolved(2));
  sel.begin_pass();  // a pass that lost the values of the bucket it resolves
  EXPECT_THROW(sel.end_pass(), std::logic_error);
}

}  // namespace
}  // namespace lw
