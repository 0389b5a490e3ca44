#include "viewer/scale_bar.h"

#include <gtest/gtest.h>

namespace lw::viewer {
namespace {

TEST(ScaleBar, PhysicalUnitsFromTheSpacing) {
  const Units mm = Units::of({0.5f, 0.5f, 2.f}, "mm");
  EXPECT_EQ(mm.name, "mm");
  // Level 3: a sample is 8 x 0.5 = 4 mm; drawn 2 px per sample: 2 mm per px.
  // At most 150 px = 300 mm: the 1-2-5 length below is 200 mm, 100 px.
  const ScaleBar b = scale_bar(mm, 3, 2.f, 150);
  EXPECT_FLOAT_EQ(b.length, 200.f);
  EXPECT_FLOAT_EQ(b.pixels, 100.f);
  EXPECT_EQ(b.label, "200 mm");
  EXPECT_EQ(format_length(12.5f, mm), "12.5 mm");
  EXPECT_EQ(format_length(1234.f, mm), "1234 mm");  // not 1.23e+03
  EXPECT_EQ(format_length(0.3f * 123, mm), "36.9 mm");
}

TEST(ScaleBar, UnitlessStoresMeasureInSamples) {
  const Units px = Units::of({1, 1, 1}, "mm");
  EXPECT_EQ(px.name, "px");
  // Level 0, 1 px per sample, at most 120 px: 100 px.
  const ScaleBar b = scale_bar(px, 0, 1.f, 120);
  EXPECT_FLOAT_EQ(b.length, 100.f);
  EXPECT_EQ(b.label, "100 px");
  const ScaleBar c = scale_bar(px, 2, 0.5f, 120);  // 8 level-0 px per screen px: 960 -> 500
  EXPECT_FLOAT_EQ(c.length, 500.f);
  EXPECT_FLOAT_EQ(c.pixels, 62.5f);
}

}  // namespace
}  // namespace lw::viewer
