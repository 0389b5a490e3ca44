#include "viewer/view_mapping.h"

#include <gtest/gtest.h>

namespace lw::viewer {
namespace {

TEST(ViewMapping, FitCentresTheImageAndRoundTrips) {
  ViewMapping v;
  v.fit(200, 100);
  v.set_frame({10, 20}, {400, 400}, 200, 100);  // fit: 2 screen px per sample
  EXPECT_FLOAT_EQ(v.scale(), 2.f);
  const glm::vec2 c = v.to_screen({100, 50});
  EXPECT_FLOAT_EQ(c.x, 210.f);
  EXPECT_FLOAT_EQ(c.y, 220.f);
  const glm::vec2 s = v.to_sample(v.to_screen({13.5f, 77.f}));
  EXPECT_FLOAT_EQ(s.x, 13.5f);
  EXPECT_FLOAT_EQ(s.y, 77.f);
}

TEST(ViewMapping, ZoomKeepsTheSampleUnderTheCursor) {
  ViewMapping v;
  v.fit(200, 100);
  v.set_frame({0, 0}, {400, 400}, 200, 100);
  const glm::vec2 cursor(123, 321);
  const glm::vec2 before = v.to_sample(cursor);
  v.zoom_at(cursor, 1.25f);
  EXPECT_FLOAT_EQ(v.scale(), 2.5f);
  const glm::vec2 after = v.to_sample(cursor);
  EXPECT_NEAR(after.x, before.x, 1e-4);
  EXPECT_NEAR(after.y, before.y, 1e-4);
  // The next frame (same panel) keeps it too.
  v.set_frame({0, 0}, {400, 400}, 200, 100);
  EXPECT_NEAR(v.to_sample(cursor).x, before.x, 1e-4);
  for (int i = 0; i < 100; ++i) v.zoom_at(cursor, 2.f);
  EXPECT_FLOAT_EQ(v.zoom(), ViewMapping::kMaxZoom);
}

TEST(ViewMapping, PanMovesByScreenPixelsAndLevelChangeKeepsTheGround) {
  ViewMapping v;
  v.fit(100, 100);
  v.set_frame({0, 0}, {200, 200}, 100, 100);  // 2 px per sample
  v.pan({20, -10});
  EXPECT_FLOAT_EQ(v.center().x, 40.f);
  EXPECT_FLOAT_EQ(v.center().y, 55.f);
  v.change_level(3, 2);  // one level finer: twice the samples
  EXPECT_FLOAT_EQ(v.center().x, 80.f);
  EXPECT_FLOAT_EQ(v.center().y, 110.f);
}

}  // namespace
}  // namespace lw::viewer
