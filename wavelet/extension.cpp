#include "wavelet/extension.h"

namespace lw {

const char* extension_abbrev(Extension e) {
  switch (e) {
    case Extension::kHalfSymmetric: return "HS";
    case Extension::kWholeSymmetric: return "WS";
    case Extension::kHalfAntisymmetric: return "HA";
    case Extension::kWholeAntisymmetric: return "WA";
    case Extension::kZero: return "Z";
  }
  return "?";
}

namespace {
// Reflect across the left end (index 0), for i < 0.
ExtendedIndex reflect_left(int i, Extension e) {
  switch (e) {
    case Extension::kHalfSymmetric: return {-i - 1, 1, true};
    case Extension::kWholeSymmetric: return {-i, 1, true};
    case Extension::kHalfAntisymmetric: return {-i - 1, -1, true};
    case Extension::kWholeAntisymmetric: return {-i, -1, true};
    case Extension::kZero: return {0, 0, true};
  }
  return {0, 0, false};
}
}  // namespace

ExtendedIndex extend_index(int i, int n, Extension left, Extension right) {
  if (i >= 0 && i < n) return {i, 1, true};
  ExtendedIndex r;
  if (i < 0) {
    r = reflect_left(i, left);
  } else {
    // Mirror the right end onto the left one: j = n-1-i < 0.
    r = reflect_left(n - 1 - i, right);
    r.index = n - 1 - r.index;
  }
  if (r.sign == 0) return {0, 0, true};
  r.ok = r.index >= 0 && r.index < n;
  return r;
}

}  // namespace lw
