// [SECTION] index
//   B-spline filters of the seed (Hasan et al.): linear (A.1), short
//   quadratic (4), short cubic (A.2), inverse powers of two cubic (18),
//   wide and optimal cubic (A.3).
//   Haar: Stollnitz et al. primer, part 1, section 2.
//   Biorthogonal / reverse biorthogonal rows of Table A.2: coefficient values
//   as tabulated by PyWavelets 1.1 (Wavelet('bior2.2') etc.), taken as
//   a = dec_lo reversed / sqrt(2), b = dec_hi reversed / sqrt(2),
//   p = rec_lo * sqrt(2), q = rec_hi * sqrt(2), zero padding removed.
//   Daubechies D4: Hasan et al. Appendix B, eq. (B.1), rescaled as above.
#include <cmath>

#include "wavelet/error.h"
#include "wavelet/filter_set.h"

namespace lw {
namespace {

// Primer part 1, section 2.1: averages (a) and differences halved (b);
// [9 7 3 5] -> [8 4 | 1 -1].
FilterSet haar() {
  return {"haar", "Haar", "Stollnitz et al. primer, part 1, section 2.1",
          {0.5, 0.5}, {0.5, -0.5}, {1.0, 1.0}, {1.0, -1.0}};
}

// Hasan et al. eq. (A.1): second-order (linear) B-spline, reversing Faber.
FilterSet linear() {
  return {"linear", "filters of second-order (linear) B-spline",
          "Hasan et al. eq. (A.1)",
          {-1.0 / 6, 1.0 / 3, 2.0 / 3, 1.0 / 3, -1.0 / 6},
          {-0.5, 1.0, -0.5},
          {0.5, 1.0, 0.5},
          {-1.0 / 6, -1.0 / 3, 2.0 / 3, -1.0 / 3, -1.0 / 6}};
}

// Hasan et al. eq. (4): short filters of quadratic B-spline (reversed Chaikin).
FilterSet short_quadratic() {
  return {"short-quadratic", "short filters of quadratic B-spline",
          "Hasan et al. eq. (4)",
          {-0.25, 0.75, 0.75, -0.25},
          {0.25, -0.75, 0.75, -0.25},
          {0.25, 0.75, 0.75, 0.25},
          {-0.25, -0.75, 0.75, 0.25}};
}

// Hasan et al. eq. (A.2): short filters of cubic B-spline.
FilterSet short_cubic() {
  return {"short-cubic", "short filters of cubic B-spline",
          "Hasan et al. eq. (A.2)",
          {-0.5, 2.0, -0.5},
          {0.25, -1.0, 1.5, -1.0, 0.25},
          {0.125, 0.5, 0.75, 0.5, 0.125},
          {0.25, 1.0, 0.25}};
}

// Hasan et al. eq. (18): inverse powers of two filters of cubic B-spline.
FilterSet cubic_inverse_powers() {
  return {"cubic-inverse-powers", "inverse powers of two filters of cubic B-spline",
          "Hasan et al. eq. (18)",
          {0.125, -0.5, 0.375, 1.0, 0.375, -0.5, 0.125},
          {-0.125, 0.5, -0.75, 0.5, -0.125},
          {0.125, 0.5, 0.75, 0.5, 0.125},
          {0.125, 0.5, 0.375, -1.0, 0.375, 0.5, 0.125}};
}

// Hasan et al. eq. (A.3): wide and optimal filters of cubic B-spline.
FilterSet optimal_cubic() {
  return {"optimal-cubic", "wide and optimal filters of cubic B-spline",
          "Hasan et al. eq. (A.3)",
          {23.0 / 196, -23.0 / 49, 9.0 / 28, 52.0 / 49, 9.0 / 28, -23.0 / 49, 23.0 / 196},
          {13.0 / 98, -26.0 / 49, 39.0 / 49, -26.0 / 49, 13.0 / 98},
          {0.125, 0.5, 0.75, 0.5, 0.125},
          {-23.0 / 208, -23.0 / 52, -63.0 / 208, 1.0, -63.0 / 208, -23.0 / 52, -23.0 / 208}};
}

// Table A.2 row 1 (with A.1): biorthogonal 2.2.
FilterSet bior22() {
  return {"bior2.2", "biorthogonal 2.2", "Hasan et al. Table A.2; values: PyWavelets bior2.2",
          {-0.125, 0.25, 0.75, 0.25, -0.125},
          {0.25, -0.5, 0.25},
          {0.5, 1.0, 0.5},
          {0.25, 0.5, -1.5, 0.5, 0.25}};
}

// Table A.2 row 2 (with eq. 4): biorthogonal 3.1.
FilterSet bior31() {
  return {"bior3.1", "biorthogonal 3.1", "Hasan et al. Table A.2; values: PyWavelets bior3.1",
          {-0.25, 0.75, 0.75, -0.25},
          {0.125, -0.375, 0.375, -0.125},
          {0.25, 0.75, 0.75, 0.25},
          {-0.5, -1.5, 1.5, 0.5}};
}

// Table A.2 row 3 (with the wide quadratic filters): biorthogonal 3.3.
FilterSet bior33() {
  return {"bior3.3", "biorthogonal 3.3", "Hasan et al. Table A.2; values: PyWavelets bior3.3",
          {3.0 / 64, -9.0 / 64, -7.0 / 64, 45.0 / 64, 45.0 / 64, -7.0 / 64, -9.0 / 64, 3.0 / 64},
          {0.125, -0.375, 0.375, -0.125},
          {0.25, 0.75, 0.75, 0.25},
          {3.0 / 32, 9.0 / 32, -7.0 / 32, -45.0 / 32, 45.0 / 32, 7.0 / 32, -9.0 / 32, -3.0 / 32}};
}

// Table A.2 row 4 (with A.2): reverse biorthogonal 2.2.
FilterSet rbior22() {
  return {"rbior2.2", "reverse biorthogonal 2.2", "Hasan et al. Table A.2; values: PyWavelets rbio2.2",
          {0.25, 0.5, 0.25},
          {0.125, 0.25, -0.75, 0.25, 0.125},
          {-0.25, 0.5, 1.5, 0.5, -0.25},
          {0.5, -1.0, 0.5}};
}

// Table A.2 row 2 (with eq. 4): reverse biorthogonal 3.1.
FilterSet rbior31() {
  return {"rbior3.1", "reverse biorthogonal 3.1", "Hasan et al. Table A.2; values: PyWavelets rbio3.1",
          {0.125, 0.375, 0.375, 0.125},
          {-0.25, -0.75, 0.75, 0.25},
          {-0.5, 1.5, 1.5, -0.5},
          {0.25, -0.75, 0.75, -0.25}};
}

// Hasan et al. Appendix B eq. (B.1): Daubechies D4, a = p, b = q (asymmetric:
// its balanced scheme needs extraordinary boundary rows, derived numerically).
FilterSet d4() {
  const double s3 = std::sqrt(3.0);
  const double k = 1.0 / 8.0;  // (1/(4 sqrt 2)) * (1/sqrt 2) for analysis
  const double m = 1.0 / 4.0;  // (1/(4 sqrt 2)) * sqrt 2 for synthesis
  return {"d4", "Daubechies D4", "Hasan et al. Appendix B eq. (B.1)",
          {k * (1 + s3), k * (3 + s3), k * (3 - s3), k * (1 - s3)},
          {k * (1 - s3), k * (-3 + s3), k * (3 + s3), k * (-1 - s3)},
          {m * (1 + s3), m * (3 + s3), m * (3 - s3), m * (1 - s3)},
          {m * (1 - s3), m * (-3 + s3), m * (3 + s3), m * (-1 - s3)}};
}

// Float32 exactness limits for integer data (levels; -1: none up to the
// 11 levels measured). Measured by tools/measure_integer_exactness: the
// deepest L whose worst round-trip error on uniform noise, a checkerboard and
// binary noise at full range stays <= 0.25 for every depth up to L. The
// high-gain sets (short cubic: |a| sums to 3) grow the error geometrically.
struct ExactLimit {
  const char* name;
  int bits8, bits16;
};
const ExactLimit kExactLimits[] = {
    {"short-cubic", 6, 2},   {"cubic-inverse-powers", -1, 8}, {"optimal-cubic", -1, 9},
    {"rbior2.2", -1, 7},     {"rbior3.1", 8, 3},
};

std::vector<FilterSet> make_all() {
  std::vector<FilterSet> sets = {haar(),    linear(),        short_quadratic(), short_cubic(),
                                 cubic_inverse_powers(), optimal_cubic(), bior22(), bior31(),
                                 bior33(),  rbior22(),       rbior31(),         d4()};
  for (FilterSet& f : sets)
    for (const ExactLimit& l : kExactLimits)
      if (f.name == l.name) {
        f.exact_levels_8bit = l.bits8;
        f.exact_levels_16bit = l.bits16;
      }
  return sets;
}

}  // namespace

const std::vector<FilterSet>& filter_sets() {
  static const std::vector<FilterSet> sets = make_all();
  return sets;
}

const FilterSet& find_filter_set(const std::string& name) {
  for (const FilterSet& f : filter_sets())
    if (f.name == name) return f;
  std::string known;
  for (const FilterSet& f : filter_sets()) known += (known.empty() ? "" : ", ") + f.name;
  throw WaveletError("filter", "unknown filter set '" + name + "' (known: " + known + ")");
}

}  // namespace lw
