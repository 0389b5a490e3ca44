// Symmetric and antisymmetric extensions of a sequence f1..fn (Hasan et al.
// section 4.2, Figure 2, after Kiya et al.). Pictured at the left end; the
// right end is the mirror image:
//
//   kHalfSymmetric       f2  f1 | f1 f2 f3 ... fn      (mirror between samples)
//   kWholeSymmetric      f3  f2 | f1 f2 f3 ... fn      (mirror on the end sample)
//   kHalfAntisymmetric  -f2 -f1 | f1 f2 f3 ... fn
//   kWholeAntisymmetric -f3 -f2 | f1 f2 f3 ... fn
//   kZero                 0   0 | f1 f2 f3 ... fn      (only where an asymmetric
//                                                       set's boundary rows take over)
#pragma once
#include <string>

namespace lw {

enum class Extension { kHalfSymmetric, kWholeSymmetric, kHalfAntisymmetric, kWholeAntisymmetric, kZero };

// "HS", "WS", "HA", "WA", "Z": the abbreviations used in notes and tests.
const char* extension_abbrev(Extension e);

// Where extended index i of a length-n sequence reads from: the real index
// and the sign (+1/-1; 0 for kZero). Indices inside [0, n) map to themselves.
// One reflection only: `ok` is false when the reflected index still falls
// outside [0, n) (the sequence is too short for that extension).
struct ExtendedIndex {
  int index = 0;
  int sign = 1;
  bool ok = true;
};
ExtendedIndex extend_index(int i, int n, Extension left, Extension right);

}  // namespace lw
