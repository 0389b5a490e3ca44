// Filter sets as data: the four filter vectors a, b, p, q of one multiresolution
// scheme, in the seed's notation (Hasan et al., section 2):
//   a, b: the nonzero entries of a representative row of the analysis matrices
//         A, B (C = A F', D = B F');
//   p, q: the nonzero entries of a representative column of the synthesis
//         matrices P, Q (F = P C' + Q D').
// Every table is normalised so that sum(a) = 1: the coarse image of every
// filter set is then in the input's units. Sets taken from orthonormal
// sources (PyWavelets' bior/rbio, Daubechies' D4) are rescaled by 1/sqrt(2)
// on analysis and sqrt(2) on synthesis, which keeps [A;B][P Q] = I.
// Their placement (which sample each filter starts at) is not part of the
// table: balanced_scheme derives it.
#pragma once
#include <string>
#include <vector>

namespace lw {

struct FilterSet {
  std::string name;    // command-line name, e.g. "short-quadratic"
  std::string title;   // what it is, e.g. "short filters of quadratic B-spline"
  std::string source;  // where the numbers come from, e.g. "Hasan et al. eq. (4)"
  std::vector<double> a, b, p, q;
  // Deepest number of 2D levels for which a float32 transform of 8-bit /
  // 16-bit integer data still rounds back to every original pixel, measured
  // with tools/measure_integer_exactness on worst-case data (-1: any depth
  // the size allows). Integer builds deeper than this are refused.
  int exact_levels_8bit = -1;
  int exact_levels_16bit = -1;
};

// All filter sets, in the order `lenswave filters` lists them.
const std::vector<FilterSet>& filter_sets();

// The set called `name`; throws WaveletError naming the known sets otherwise.
const FilterSet& find_filter_set(const std::string& name);

// The default of the seed's prototype (section 6.1): short quadratic B-spline.
inline const char* default_filter_name() { return "short-quadratic"; }
// The default of the reversible integer transform (lossless compact stores):
// bior2.2, whose lifting form is JPEG 2000's 5/3; its stores measured
// 15-25% smaller than short-quadratic's on photographs
// (bench/store_choices.sh).
inline const char* default_integer_filter_name() { return "bior2.2"; }

}  // namespace lw
