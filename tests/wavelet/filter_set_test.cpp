#include "wavelet/filter_set.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "wavelet/error.h"

namespace lw {
namespace {

TEST(FilterSet, EveryIssueNameIsListed) {
  for (const char* name : {"haar", "linear", "short-quadratic", "short-cubic", "cubic-inverse-powers", "optimal-cubic",
                           "bior2.2", "bior3.1", "bior3.3", "rbior2.2", "rbior3.1", "d4"})
    EXPECT_EQ(find_filter_set(name).name, name);
  EXPECT_EQ(filter_sets().size(), 12u);
  EXPECT_EQ(std::string(default_filter_name()), "short-quadratic");
}

TEST(FilterSet, UnknownNameSaysWhatIsKnown) {
  try {
    find_filter_set("bogus");
    FAIL();
  } catch (const WaveletError& e) {
    EXPECT_NE(std::string(e.what()).find("bogus"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("short-quadratic"), std::string::npos);
  }
}

// Normalisation of every table: coarse images are in the input's units,
// and the synthesis lowpass doubles (one coarse sample feeds two fine ones).
TEST(FilterSet, LowpassGains) {
  for (const FilterSet& f : filter_sets()) {
    EXPECT_NEAR(std::accumulate(f.a.begin(), f.a.end(), 0.0), 1.0, 1e-12) << f.name;
    EXPECT_NEAR(std::accumulate(f.p.begin(), f.p.end(), 0.0), 2.0, 1e-12) << f.name;
    EXPECT_NEAR(std::accumulate(f.b.begin(), f.b.end(), 0.0), 0.0, 1e-12) << f.name;
  }
}

// Symmetric / antisymmetric structure of Table A.2 (columns a, b, p, q).
TEST(FilterSet, SymmetryMatchesTableA2) {
  const auto sym = [](const std::vector<double>& v) {
    bool s = true, a = true;
    for (size_t i = 0; i < v.size(); ++i) {
      s = s && std::fabs(v[i] - v[v.size() - 1 - i]) < 1e-12;
      a = a && std::fabs(v[i] + v[v.size() - 1 - i]) < 1e-12;
    }
    return s ? 'S' : a ? 'A' : '-';
  };
  const std::pair<const char*, const char*> rows[] = {
      {"linear", "SSSS"},  {"bior2.2", "SSSS"},  {"short-quadratic", "SASA"}, {"bior3.1", "SASA"},
      {"rbior3.1", "SASA"}, {"bior3.3", "SASA"}, {"short-cubic", "SSSS"},     {"rbior2.2", "SSSS"},
      {"cubic-inverse-powers", "SSSS"}, {"optimal-cubic", "SSSS"}};
  for (const auto& [name, want] : rows) {
    const FilterSet& f = find_filter_set(name);
    const std::string got = {sym(f.a), sym(f.b), sym(f.p), sym(f.q)};
    EXPECT_EQ(got, want) << name;
  }
  const FilterSet& d4 = find_filter_set("d4");
  EXPECT_EQ(sym(d4.a), '-');  // Appendix B: asymmetric
}

}  // namespace
}  // namespace lw
