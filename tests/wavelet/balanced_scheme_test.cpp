#include "wavelet/balanced_scheme.h"

#include <gtest/gtest.h>

#include <cmath>

namespace lw {
namespace {

struct End {
  Extension type;
  int count;
};
const End kNone{Extension::kHalfSymmetric, 0};
constexpr Extension HS = Extension::kHalfSymmetric, WS = Extension::kWholeSymmetric, HA = Extension::kHalfAntisymmetric;

// Table A.2, read off its F', C' and D' columns (odd end on the right,
// i.e. the first level).
struct Row {
  const char* filter;
  Extension fine;
  int fine_left, fine_right;
  End c_left, c_right, d_left, d_right;
};
const Row kTableA2[] = {
    {"linear", WS, 1, 2, {HS, 1}, kNone, {WS, 1}, {HS, 1}},
    {"bior2.2", WS, 1, 2, {HS, 1}, kNone, {WS, 1}, {HS, 1}},
    {"short-quadratic", HS, 1, 1, {HS, 1}, {HS, 1}, {HA, 1}, {HA, 1}},
    {"bior3.1", HS, 1, 1, {HS, 1}, {HS, 1}, {HA, 1}, {HA, 1}},
    {"rbior3.1", HS, 1, 1, {HS, 1}, {HS, 1}, {HA, 1}, {HA, 1}},
    {"bior3.3", HS, 3, 3, {HS, 1}, {HS, 1}, {HA, 2}, {HA, 2}},
    {"short-cubic", WS, 1, 2, {WS, 1}, {HS, 1}, {HS, 1}, kNone},
    {"rbior2.2", WS, 1, 2, {WS, 1}, {HS, 1}, {HS, 1}, kNone},
    {"cubic-inverse-powers", WS, 2, 3, {HS, 1}, {WS, 1}, {WS, 1}, {HS, 2}},
    {"optimal-cubic", WS, 2, 3, {HS, 1}, {WS, 1}, {WS, 1}, {HS, 2}},
};

void expect_end(const EndExtension& got, const End& want, const std::string& what) {
  EXPECT_EQ(got.count, want.count) << what;
  if (want.count > 0) {
    EXPECT_EQ(extension_abbrev(got.type), std::string(extension_abbrev(want.type))) << what;
  }
}

TEST(BalancedScheme, DerivedExtensionsEqualTableA2) {
  for (const Row& r : kTableA2) {
    const LineScheme& s = BalancedScheme::of(r.filter).level(1);
    EXPECT_TRUE(s.regular()) << r.filter;
    EXPECT_EQ(s.fine_ext, r.fine) << r.filter;
    EXPECT_EQ(s.fine_left, r.fine_left) << r.filter;
    EXPECT_EQ(s.fine_right, r.fine_right) << r.filter;
    expect_end(s.c_left, r.c_left, std::string(r.filter) + " C' left");
    expect_end(s.c_right, r.c_right, std::string(r.filter) + " C' right");
    expect_end(s.d_left, r.d_left, std::string(r.filter) + " D' left");
    expect_end(s.d_right, r.d_right, std::string(r.filter) + " D' right");
  }
}

// Section 5.1 step 2b: the odd end alternates between levels, and the
// scheme of an odd-end-left level is the mirror image of the first.
TEST(BalancedScheme, OddEndAlternates) {
  for (const FilterSet& f : filter_sets()) {
    const BalancedScheme& b = BalancedScheme::of(f);
    const int x = b.extra_samples();
    EXPECT_EQ(x, static_cast<int>(std::max(f.a.size(), f.b.size())) - 2) << f.name;  // eq. (6)
    EXPECT_EQ(b.level(1).fine_left + b.level(1).fine_right, x);
    EXPECT_EQ(b.level(1).fine_right, (x + 1) / 2) << f.name;
    EXPECT_EQ(b.level(2).fine_left, (x + 1) / 2) << f.name;
    EXPECT_EQ(b.level(3).fine_right, (x + 1) / 2) << f.name;
    const LineScheme& r = b.level(1);
    const LineScheme& l = b.level(2);
    EXPECT_EQ(r.c_left.count, l.c_right.count) << f.name;
    EXPECT_EQ(r.d_left.count, l.d_right.count) << f.name;
    if (r.c_left.count) {
      EXPECT_EQ(r.c_left.type, l.c_right.type) << f.name;
    }
    if (r.d_right.count) {
      EXPECT_EQ(r.d_right.type, l.d_left.type) << f.name;
    }
  }
}

// Perfect reconstruction of the matrix forms for every length the scheme
// accepts: S * M = I, both odd ends.
TEST(BalancedScheme, PerfectReconstructionForEveryLength) {
  for (const FilterSet& f : filter_sets()) {
    const BalancedScheme& b = BalancedScheme::of(f);
    for (int level = 1; level <= 2; ++level) {
      const LineScheme& s = b.level(level);
      EXPECT_LE(s.min_coarse, 2) << f.name;
      for (int n = s.min_coarse; n <= 40; ++n) {
        bool ok1, ok2;
        const DenseMatrix m = analysis_matrix(f, s, n, &ok1);
        const DenseMatrix sy = synthesis_matrix(f, s, n, &ok2);
        ASSERT_TRUE(ok1 && ok2) << f.name << " n=" << n;
        EXPECT_LT(distance_to_identity(multiply(sy, m)), 1e-12) << f.name << " n=" << n;
        EXPECT_LT(distance_to_identity(multiply(m, sy)), 1e-12) << f.name << " n=" << n;
      }
    }
  }
}

// The balanced layout pairs coarse sample i with detail sample i: their
// filters are centred within one fine sample of each other.
TEST(BalancedScheme, CoarseAndDetailPair) {
  for (const FilterSet& f : filter_sets()) {
    const LineScheme& s = BalancedScheme::of(f).level(1);
    const double ca = s.a_origin + (f.a.size() - 1) / 2.0, cb = s.b_origin + (f.b.size() - 1) / 2.0;
    EXPECT_LE(std::fabs(ca - cb), 1.0) << f.name;
  }
}

void expect_row(const DenseMatrix& m, int row, const std::vector<double>& want, const char* what) {
  for (int c = 0; c < m.cols; ++c)
    EXPECT_NEAR(m(row, c), c < static_cast<int>(want.size()) ? want[c] : 0.0, 1e-12) << what << " column " << c;
}

// Equations (7), (9)-(11): short quadratic filters on 8 samples.
TEST(BalancedScheme, WorkedExampleShortQuadratic) {
  const FilterSet& f = find_filter_set("short-quadratic");
  const LineScheme& s = BalancedScheme::of(f).level(1);
  bool ok;
  const DenseMatrix a = analysis_matrix(f, s, 4, &ok);
  // (7): c1 = -1/4 f1 + 3/4 f1 + 3/4 f2 - 1/4 f3; d1 = 1/4 f1 - 3/4 f1 + 3/4 f2 - 1/4 f3.
  expect_row(a, 0, {0.5, 0.75, -0.25}, "eq 7 c1");
  expect_row(a, 4, {-0.5, 0.75, -0.25}, "eq 7 d1");
  const DenseMatrix p = synthesis_matrix(f, s, 4, &ok);
  // (9)-(10): f1 = c1 - d1.  (11): f8 = c4 + d4.  Columns: c1..c4, d1..d4.
  expect_row(p, 0, {1, 0, 0, 0, -1, 0, 0, 0}, "eq 9 f1");
  expect_row(p, 7, {0, 0, 0, 1, 0, 0, 0, 1}, "eq 11 f8");
  // Interior, Figure 5: f2 = 3/4 c1 + 1/4 c2 + 3/4 d1 - 1/4 d2.
  expect_row(p, 1, {0.75, 0.25, 0, 0, 0.75, -0.25, 0, 0}, "f2");
}

// Equations (19)-(24): inverse powers of two cubic filters on 8 samples.
TEST(BalancedScheme, WorkedExampleInversePowersCubic) {
  const FilterSet& f = find_filter_set("cubic-inverse-powers");
  const LineScheme& s = BalancedScheme::of(f).level(1);
  bool ok;
  const DenseMatrix a = analysis_matrix(f, s, 4, &ok);
  expect_row(a, 0, {0.375, 0.5, 0.5, -0.5, 0.125}, "eq 19 c1");
  expect_row(a, 4, {-0.75, 1.0, -0.25}, "eq 19 d1");
  expect_row(a, 2, {0, 0, 0.125, -0.5, 0.375, 1.0, 0.5, -0.5}, "eq 22 c3");
  expect_row(a, 3, {0, 0, 0, 0, 0.25, -1.0, 0.75, 1.0}, "eq 22 c4");
  expect_row(a, 7, {0, 0, 0, 0, -0.125, 0.5, -0.875, 0.5}, "eq 22 d4");
  const DenseMatrix p = synthesis_matrix(f, s, 4, &ok);
  expect_row(p, 0, {1, 0, 0, 0, -1, 1, 0, 0}, "eq 20 f1");
  expect_row(p, 1, {0.875, 0.125, 0, 0, 0.375, 0.5, 0.125, 0}, "eq 20 f2");
  expect_row(p, 5, {0, 0.125, 0.75, 0.125, 0, 0.125, 0.375, 0.5}, "eq 23 f6");
  expect_row(p, 6, {0, 0, 0.5, 0.5, 0, 0, 0.5, -0.5}, "eq 23 f7");
  expect_row(p, 7, {0, 0, 0.25, 0.75, 0, 0, 0.25, 0.75}, "eq 23 f8");
}

// Appendix B: D4 needs two extraordinary values, (-2+sqrt3)/sqrt2 and
// (2+sqrt3)/sqrt2 in the orthonormal scaling (x sqrt2 in ours).
TEST(BalancedScheme, D4ExtraordinaryBoundaryFilters) {
  const LineScheme& s = BalancedScheme::of("d4").level(1);
  ASSERT_FALSE(s.regular());
  ASSERT_EQ(s.left_rows.size(), 1u);
  ASSERT_EQ(s.right_rows.size(), 1u);
  EXPECT_EQ(s.left_rows[0].offset, 0);
  ASSERT_EQ(s.left_rows[0].d.size(), 1u);
  EXPECT_NEAR(s.left_rows[0].c[0], 1.0, 1e-12);
  EXPECT_NEAR(s.left_rows[0].d[0], -2 + std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(s.right_rows[0].c[0], 1.0, 1e-12);
  EXPECT_NEAR(s.right_rows[0].d[0], 2 + std::sqrt(3.0), 1e-12);
}

}  // namespace
}  // namespace lw
