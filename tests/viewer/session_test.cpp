#include "viewer/session.h"
#include "tests/test_util.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace lw::viewer {
namespace {

TEST(Session, RoundTripsThroughJson) {
  Session s;
  s.store = "/data/head.exr";
  s.slice = 7;
  s.context_level = 3;
  s.windows = {{1, 2, 3}, {40, 50, 0, 0.25f, 12, true, 5.f, 60.f}};
  s.display.linear = true;
  s.display = {10.f, 900.f, 2.2f, "magma", true, {4, 2, 1}};
  s.auto_contrast = false;
  s.linked = true;
  s.diff_a = 0;
  s.diff_b = 1;
  s.swipe_a = 0;
  s.swipe_b = 1;
  s.swipe_at = 0.25f;
  s.fps = 12;
  const std::string path = test::temp_dir("session") + "/session.json";
  save_session(s, path);
  const Session t = load_session(path);
  EXPECT_EQ(t.store, s.store);
  EXPECT_EQ(t.slice, 7);
  EXPECT_EQ(t.context_level, 3);
  ASSERT_EQ(t.windows.size(), 2u);
  EXPECT_EQ(t.windows[1].x, 40);
  EXPECT_EQ(t.windows[0].levels_up, 3);
  EXPECT_FLOAT_EQ(t.windows[0].keep, 1.f);
  EXPECT_FLOAT_EQ(t.windows[1].keep, 0.25f);
  EXPECT_EQ(t.display.colormap, "magma");
  EXPECT_FLOAT_EQ(t.display.gamma, 2.2f);
  EXPECT_TRUE(t.linked);
  EXPECT_TRUE(t.display.linear);
  EXPECT_EQ(t.display.channels, (std::vector<int>{4, 2, 1}));
  EXPECT_EQ(t.windows[0].pinned, -1);
  EXPECT_FALSE(t.windows[0].own_limits);
  EXPECT_EQ(t.windows[1].pinned, 12);
  EXPECT_TRUE(t.windows[1].own_limits);
  EXPECT_FLOAT_EQ(t.windows[1].high, 60.f);
  EXPECT_EQ(t.diff_b, 1);
  EXPECT_EQ(t.swipe_b, 1);
  EXPECT_FLOAT_EQ(t.swipe_at, 0.25f);
  std::ofstream(path) << R"({"display": {"interpolation": "cubic"}})";
  EXPECT_THROW(load_session(path), std::runtime_error);
  std::ofstream(path) << R"({"display": {"channels": [1, 2]}})";
  EXPECT_THROW(load_session(path), std::runtime_error);
  std::ofstream(path) << "{ not json";
  EXPECT_THROW(load_session(path), std::runtime_error);
  EXPECT_THROW(load_session(path + ".missing"), std::runtime_error);
}

}  // namespace
}  // namespace lw::viewer
