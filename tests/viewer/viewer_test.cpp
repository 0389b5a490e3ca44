// The viewer in a real window under Xvfb with Mesa: what it draws in a
// close-up equals `lenswave roi` for the same window after the same display
// mapping, and bad input gives a dialog or a one-line error.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "io/image_io.h"
#include "tests/test_util.h"
#include "viewer/display_mapping.h"

namespace lw {
namespace {

std::string dir() {
  static const std::string d = test::temp_dir("view");
  return d;
}

std::pair<int, std::string> shell(const std::string& cmd) { return test::run_command(cmd); }

const std::string kXvfb = "xvfb-run -a -s '-screen 0 1600x1000x24' ";

void expect_closeups_match(const std::string& store, const std::string& args, int expected_closeups) {
  const std::string shot = dir() + "/shot.png";
  auto [rc, out] = shell(kXvfb + LENSWAVE_VIEW_BIN + " " + store + " --screenshot " + shot +
                         " --size 1500x900 --one-to-one " + args);
  ASSERT_EQ(rc, 0) << out;
  std::ifstream f(shot + ".json");
  const nlohmann::json j = nlohmann::json::parse(f);
  viewer::DisplaySettings d;
  d.low = j["display"]["low"];
  d.high = j["display"]["high"];
  d.gamma = j["display"]["gamma"];
  d.colormap = j["display"]["colormap"];
  const Image screen = read_image(shot);
  ASSERT_EQ(static_cast<int>(j["closeups"].size()), expected_closeups);
  for (const auto& c : j["closeups"]) {
    const int x0 = static_cast<int>(c["x"].get<float>()), y0 = static_cast<int>(c["y"].get<float>());
    const int n = c["samples"], r = c["levels_up"];
    ASSERT_EQ(c["size"].get<float>(), static_cast<float>(n));  // one screen pixel per sample
    const std::string roi = dir() + "/roi.exr";
    auto [rc2, out2] = shell(std::string(LENSWAVE_BIN) + " roi " + store + " --slice " + std::to_string(j["slice"].get<int>()) +
                             " --context-level " + std::to_string(j["context_level"].get<int>()) + " --at " +
                             std::to_string(c["window"][0].get<int>()) + "," + std::to_string(c["window"][1].get<int>()) +
                             " --levels " + std::to_string(r) + " -o " + roi);
    ASSERT_EQ(rc2, 0) << out2;
    const Image w = read_image(roi);
    ASSERT_EQ(w.width, n);
    int worst = 0;
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        float v[3];
        for (int ch = 0; ch < w.channels() && ch < 3; ++ch) v[ch] = w.plane(ch)[y * n + x];
        const auto want = viewer::display_rgb(v, w.channels(), d);
        for (int ch = 0; ch < 3; ++ch) {
          const float got = screen.plane(ch)[static_cast<size_t>(y0 + y) * screen.width + x0 + x];
          worst = std::max(worst, std::abs(static_cast<int>(got) - static_cast<int>(want[ch])));
        }
      }
    EXPECT_LE(worst, 1) << "close-up at " << x0 << "," << y0;  // GPU vs CPU rounding only
  }
}

std::string build_store(const std::string& input, const std::string& name, const std::string& extra = "") {
  const std::string out = dir() + "/" + name;
  auto [rc, text] = shell(std::string(LENSWAVE_BIN) + " build " + input + " -o " + out + " -q " + extra);
  EXPECT_EQ(rc, 0) << text;
  return out;
}

TEST(Viewer, CloseupsEqualRoiGrayWithColormap) {
  const std::string store = build_store(std::string(LENSWAVE_SOURCE_DIR) + "/samples/head_phantom", "head.exr", "--levels 3");
  expect_closeups_match(store, "--slice 5 --context-level 3 --roi 0,0,2 --roi 0,0,1 --colormap viridis", 2);
}

TEST(Viewer, CloseupsEqualRoiRgb) {
  const std::string store = build_store(std::string(LENSWAVE_SOURCE_DIR) + "/samples/astronaut.png", "astro.exr", "--levels 4");
  expect_closeups_match(store, "--context-level 3 --roi 30,30,2 --roi 5,12,3", 2);
}

// As a person would: clicks add windows, a drag far past the image leaves
// the window at the image's edge, the wheel and keys move through the
// slices, F12 saves a screenshot (xdotool drives a real window under Xvfb).
TEST(Viewer, MouseAndKeys) {
  const std::string store = build_store(std::string(LENSWAVE_SOURCE_DIR) + "/samples/head_phantom", "people.exr", "--levels 3");
  const std::string work = dir() + "/people";
  std::filesystem::create_directories(work);
  const std::string script =
      "cd " + work + " && (" + LENSWAVE_VIEW_BIN + " " + store + " --size 1400x800 --context-level 2 & pid=$!; " +
      "W=$(xdotool search --sync --name Lenswave | head -1); sleep 1; "
      "xdotool mousemove --window $W 300 300 click 1; sleep 0.4; "
      "xdotool mousemove --window $W 500 450 click 1; sleep 0.4; "
      "xdotool mousemove --window $W 505 455 mousedown 1; sleep 0.3; "
      "xdotool mousemove --window $W 700 700; sleep 0.3; xdotool mousemove --window $W 805 795; sleep 0.3; "
      "xdotool mouseup 1; sleep 0.4; "
      "xdotool mousemove --window $W 300 300 click 5; sleep 0.4; xdotool click 5; sleep 0.4; "
      "xdotool key --window $W Down; sleep 0.4; xdotool key --window $W Next; sleep 0.4; "
      "xdotool key --window $W F12; sleep 1.5; kill $pid; wait $pid)";
  auto [rc, out] = shell(kXvfb + "bash -c '" + script + "'");
  ASSERT_TRUE(std::filesystem::exists(work + "/lenswave-view.png.json")) << out;
  std::ifstream f(work + "/lenswave-view.png.json");
  const nlohmann::json j = nlohmann::json::parse(f);
  EXPECT_EQ(j["slice"].get<int>(), 2 + 1 + 10);  // two wheel steps, Down, PageDown
  ASSERT_EQ(j["closeups"].size(), 2u);
  const int cw = j["context_size"][0], ch = j["context_size"][1];
  for (const auto& c : j["closeups"]) {
    EXPECT_GE(c["window"][0].get<int>(), 0);
    EXPECT_LE(c["window"][0].get<int>(), cw - 32);
    EXPECT_LE(c["window"][1].get<int>(), ch - 32);
  }
  // The dragged window stopped at the bottom-right corner of the image.
  EXPECT_EQ(j["closeups"][1]["window"][0].get<int>(), cw - 32);
  EXPECT_EQ(j["closeups"][1]["window"][1].get<int>(), ch - 32);
}

TEST(Viewer, LenswaveViewStartsTheViewer) {
  const std::string store = build_store(std::string(LENSWAVE_SOURCE_DIR) + "/samples/astronaut.png", "via.exr", "--levels 3");
  auto [rc, out] = shell(kXvfb + LENSWAVE_BIN + " view " + store + " --screenshot " + dir() + "/via.png --size 800x500");
  EXPECT_EQ(rc, 0) << out;
  EXPECT_EQ(read_image(dir() + "/via.png").width, 800);
}

TEST(Viewer, BadInput) {
  // A store that fails to open: the viewer starts and shows why (scripted: exits saying it).
  std::ofstream(dir() + "/broken.exr") << "not an exr";
  auto [rc, out] = shell(kXvfb + LENSWAVE_VIEW_BIN + " " + dir() + "/broken.exr --screenshot " + dir() + "/b.png");
  EXPECT_NE(rc, 0);
  EXPECT_NE(out.find("broken.exr"), std::string::npos) << out;
  // No display at all: one line, non-zero.
  auto [rc2, out2] = shell(std::string("env -u DISPLAY -u WAYLAND_DISPLAY ") + LENSWAVE_VIEW_BIN + " --screenshot " + dir() + "/c.png");
  EXPECT_NE(rc2, 0);
  EXPECT_EQ(std::count(out2.begin(), out2.end(), '\n'), 1) << out2;
  EXPECT_EQ(out2.rfind("lenswave-view: ", 0), 0u) << out2;
}

}  // namespace
}  // namespace lw
