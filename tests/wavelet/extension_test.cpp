#include "wavelet/extension.h"

#include <gtest/gtest.h>

namespace lw {
namespace {

// Extended sequence of f0..f4 from index -3 to 7, as (sign, index) pairs
// rendered like the pictures in extension.h.
std::string picture(Extension e) {
  std::string s;
  for (int i = -3; i < 8; ++i) {
    const ExtendedIndex x = extend_index(i, 5, e, e);
    if (i == 0 || i == 5) s += "| ";
    if (x.sign == 0) s += "0 ";
    else s += std::string(x.sign < 0 ? "-" : "") + "f" + std::to_string(x.index) + " ";
  }
  return s;
}

TEST(Extension, Figure2Pictures) {
  EXPECT_EQ(picture(Extension::kHalfSymmetric), "f2 f1 f0 | f0 f1 f2 f3 f4 | f4 f3 f2 ");
  EXPECT_EQ(picture(Extension::kWholeSymmetric), "f3 f2 f1 | f0 f1 f2 f3 f4 | f3 f2 f1 ");
  EXPECT_EQ(picture(Extension::kHalfAntisymmetric), "-f2 -f1 -f0 | f0 f1 f2 f3 f4 | -f4 -f3 -f2 ");
  EXPECT_EQ(picture(Extension::kWholeAntisymmetric), "-f3 -f2 -f1 | f0 f1 f2 f3 f4 | -f3 -f2 -f1 ");
  EXPECT_EQ(picture(Extension::kZero), "0 0 0 | f0 f1 f2 f3 f4 | 0 0 0 ");
}

TEST(Extension, MixedEndsAndTooShort) {
  EXPECT_EQ(extend_index(-1, 4, Extension::kHalfSymmetric, Extension::kWholeSymmetric).index, 0);
  EXPECT_EQ(extend_index(4, 4, Extension::kHalfSymmetric, Extension::kWholeSymmetric).index, 2);
  EXPECT_FALSE(extend_index(-3, 2, Extension::kWholeSymmetric, Extension::kWholeSymmetric).ok);
  EXPECT_TRUE(extend_index(-2, 2, Extension::kHalfSymmetric, Extension::kHalfSymmetric).ok);
}

}  // namespace
}  // namespace lw
