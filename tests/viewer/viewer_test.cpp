// The viewer in a real window under Xvfb with Mesa: what it draws in a
// close-up equals `lenswave roi` for the same window after the same display
// mapping, and bad input gives a dialog or a one-line error.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>

#include "common/georef.h"
#include "io/image_io.h"
#include "pipeline/reconstruct.h"
#include "store/store.h"
#include "tests/io/io_test_util.h"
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

// Shell: W = the viewer's window, waiting at most 30 s (xdotool's --sync
// alone waits forever, until ctest's timeout); on time out the viewer ($pid)
// is stopped and the script fails with a message.
const std::string kAwaitWindow =
    "W=$(timeout 30 xdotool search --sync --name Lenswave | head -1); "
    "[ -n \"$W\" ] || { echo 'timed out: no Lenswave window within 30 s'; kill $pid; exit 1; }; ";

// The channel that shows as screen channel `ch` (0, 1, 2).
int shown_channel(const viewer::DisplaySettings& d, int available, int ch) {
  const std::vector<int> c = viewer::shown_channels(d, available);
  return c[c.size() == 3 ? ch : 0];
}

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
  d.channels = j["display"]["channels"].get<std::vector<int>>();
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
    int worst = 0, edges = 0;
    std::string where;
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        std::vector<float> v(w.channels());
        for (int ch = 0; ch < w.channels(); ++ch) v[ch] = w.plane(ch)[y * n + x];
        const auto want = viewer::display_rgb(v.data(), w.channels(), d);
        for (int ch = 0; ch < 3; ++ch) {
          // A value on a rounding edge (1.5 of 8-bit data) rounds either
          // way after the viewer's and roi's reconstructions differ in the
          // last bit; every other sample must give its byte exactly.
          const float level = viewer::display_level(v[shown_channel(d, w.channels(), ch)], d);
          if (std::fabs(level - std::floor(level) - 0.5f) < 1e-3f) {
            ++edges;
            continue;
          }
          const float got = screen.plane(ch)[static_cast<size_t>(y0 + y) * screen.width + x0 + x];
          const int off = std::abs(static_cast<int>(got) - static_cast<int>(want[ch]));
          if (off > worst)
            where = "sample " + std::to_string(x) + "," + std::to_string(y) + " channel " + std::to_string(ch) + " value " +
                    std::to_string(v[shown_channel(d, w.channels(), ch)]) + ": screen " + std::to_string(static_cast<int>(got)) +
                    ", expected " + std::to_string(want[ch]);
          worst = std::max(worst, off);
        }
      }
    EXPECT_EQ(worst, 0) << "close-up at " << x0 << "," << y0 << ", " << where;
    // At most about 4% on a rounding edge (bior2.2's close-up gives many
    // halves; the others under 0.5%): more skipped means fewer checked.
    EXPECT_LT(edges * 20, n * n * 3) << edges << " of " << n * n * 3 << " bytes on a rounding edge";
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

// Six channels (the photograph and its negative): any three shown as RGB,
// or one through a colormap, pixel for pixel the picked channels of `roi`.
std::string six_channel_store() {
  const std::string tif = dir() + "/six.tif";
  auto [rc, out] = shell("oiiotool " + std::string(LENSWAVE_SOURCE_DIR) +
                         "/samples/astronaut.png --dup --invert --chappend --chnames c0,c1,c2,c3,c4,c5 -d uint8 -o " + tif);
  EXPECT_EQ(rc, 0) << out;
  return build_store(tif, "six.lws", "--levels 4");
}

TEST(Viewer, PickedChannelsOfSix) {
  const std::string store = six_channel_store();
  expect_closeups_match(store, "--context-level 3 --roi 30,30,2 --channels 4,2,1", 1);
  expect_closeups_match(store, "--context-level 3 --roi 30,30,1 --channels 5 --colormap viridis", 1);
  std::ifstream f(dir() + "/shot.png.json");
  EXPECT_EQ(nlohmann::json::parse(f)["display"]["channels"], nlohmann::json::array({5}));
  auto [rc, out] = shell(kXvfb + LENSWAVE_VIEW_BIN + " " + store + " --screenshot " + dir() + "/bad.png --channels 4,2");
  EXPECT_EQ(rc, 2);
  EXPECT_NE(out.find("--channels"), std::string::npos) << out;
  // A channel the store does not have: one line naming the store, non-zero.
  auto [rc2, out2] = shell(kXvfb + LENSWAVE_VIEW_BIN + " " + store + " --screenshot " + dir() + "/bad.png --channels 6");
  EXPECT_NE(rc2, 0);
  EXPECT_NE(out2.find("six.lws: --channels 6: it has 6 channel(s), 0-5"), std::string::npos) << out2;
}

// As a person would: clicks add windows, a drag far past the image leaves
// the window at the image's edge, the wheel and keys move through the
// slices, F12 saves a screenshot (xdotool drives a real window under Xvfb).
// Each step waits for the viewer to show it in its state file (the mouse
// where ImGui saw it, the windows, the slice), never for a fixed time.
TEST(Viewer, MouseAndKeys) {
  const std::string store = build_store(std::string(LENSWAVE_SOURCE_DIR) + "/samples/head_phantom", "people.exr", "--levels 3");
  const std::string work = dir() + "/people";
  std::filesystem::create_directories(work);
  // A session with no windows on slice 0 (a store opened afresh starts on
  // its middle slice with one close-up at the centre).
  std::ofstream(work + "/start.json") << nlohmann::json{{"store", store}, {"slice", 0}, {"context_level", 2},
                                                        {"windows", nlohmann::json::array()}}.dump() << "\n";
  // await_state PATTERN: polls the state file for an extended regex, at most 20 s.
  const std::string until =
      "await_state() { for i in $(seq 400); do grep -Eq \"$1\" state.json 2>/dev/null && return 0; sleep 0.05; done; "
      "echo \"timed out waiting for $1: $(cat state.json)\"; kill $pid; exit 1; }; ";
  const std::string script =
      "cd " + work + " && " + until + "(" + LENSWAVE_VIEW_BIN + " --session start.json" +
      " --size 1400x800 --state-file state.json & pid=$!; " +
      kAwaitWindow + "await_state '\"slice\":0'; "
      "xdotool mousemove --window $W 300 300; await_state '\"mouse\":\\[300,300\\]'; xdotool click 1; "
      "await_state '\"windows\":\\[\\[[0-9]+,[0-9]+\\]\\]'; await_state '\"mouse_down\":false'; "
      "xdotool mousemove --window $W 500 450; await_state '\"mouse\":\\[500,450\\]'; xdotool click 1; "
      "await_state '\"windows\":\\[\\[[0-9]+,[0-9]+\\],\\[[0-9]+,[0-9]+\\]\\]'; await_state '\"mouse_down\":false'; "
      "xdotool mousemove --window $W 505 455; await_state '\"mouse\":\\[505,455\\]'; xdotool mousedown 1; await_state '\"dragging\":1'; "
      "xdotool mousemove --window $W 700 700; await_state '\"mouse\":\\[700,700\\]'; "
      "xdotool mousemove --window $W 805 795; await_state '\"mouse\":\\[805,795\\]'; "
      "xdotool mouseup 1; await_state '\"dragging\":-1'; "
      "xdotool mousemove --window $W 300 300; await_state '\"mouse\":\\[300,300\\]'; "
      "xdotool click 5; await_state '\"slice\":1,'; xdotool click 5; await_state '\"slice\":2,'; "
      "xdotool key --window $W Down; await_state '\"slice\":3,'; xdotool key --window $W Next; await_state '\"slice\":13,'; "
      "xdotool key --window $W F12; "
      "for i in $(seq 400); do [ -f lenswave-view.png.json ] && break; sleep 0.05; done; kill $pid; wait $pid)";
  std::ofstream(work + "/drive.sh") << script << "\n";
  auto [rc, out] = shell(kXvfb + "bash " + work + "/drive.sh");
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

// A georeferenced store: the readout under the mouse gives the map
// coordinates of the sample's centre and the CRS, beside the sample position
// (read from the state file, which carries the readout text).
TEST(Viewer, ReadoutShowsMapCoordinates) {
  if (shell("command -v gdal_translate").first != 0) GTEST_SKIP() << "needs gdal-bin";
  const std::string work = dir() + "/geo";
  std::filesystem::create_directories(work);
  // 10 m pixels in UTM 33N, upper-left corner (500000, 4650000).
  auto [rc, out] = shell("gdal_translate -q -of GTiff -a_srs EPSG:32633 -a_ullr 500000 4650000 505120 4644880 " +
                         std::string(LENSWAVE_SOURCE_DIR) + "/samples/astronaut.png " + work + "/map.tif");
  ASSERT_EQ(rc, 0) << out;
  const std::string store = build_store(work + "/map.tif", "geo/map.lws", "--levels 3");
  const std::string until =
      "await_state() { for i in $(seq 400); do grep -Eq \"$1\" state.json 2>/dev/null && return 0; sleep 0.05; done; "
      "echo \"timed out waiting for $1: $(cat state.json)\"; kill $pid; exit 1; }; ";
  // Level 0, and level 2, where a sample's centre is not 4 times level 0's:
  // the filter's phase moves it (level_sampling), in x and in y.
  for (const int level : {0, 2}) {
    SCOPED_TRACE("context level " + std::to_string(level));
    std::filesystem::remove(work + "/state.json");
    const std::string script = "cd " + work + " && " + until + "(" + LENSWAVE_VIEW_BIN + " " + store +
                               " --size 1400x800 --context-level " + std::to_string(level) +
                               " --state-file state.json & pid=$!; " + kAwaitWindow +
                               "await_state '\"slice\":0'; "
                               "xdotool mousemove --window $W 300 300; await_state '\"readout\":\"[^\"]*map'; kill $pid; wait $pid)";
    std::ofstream(work + "/drive.sh") << script << "\n";
    auto [rc2, out2] = shell(kXvfb + "bash " + work + "/drive.sh");
    std::ifstream f(work + "/state.json");
    const std::string readout = nlohmann::json::parse(f)["readout"];
    ASSERT_NE(readout.find("map "), std::string::npos) << readout << out2;
    int x = -1, y = -1;
    double mx = 0, my = 0;
    ASSERT_EQ(std::sscanf(readout.c_str(), "%d px, %d px:", &x, &y), 2) << readout;
    ASSERT_EQ(std::sscanf(readout.c_str() + readout.find("map "), "map %lf, %lf", &mx, &my), 2) << readout;
    EXPECT_GT(x, 0);
    EXPECT_GT(y, 0);
    if (level == 0) {
      // Level 0: sample (x, y) has its centre at (x + 0.5, y + 0.5) pixels.
      EXPECT_DOUBLE_EQ(mx, 500000 + (x + 0.5) * 10);
      EXPECT_DOUBLE_EQ(my, 4650000 - (y + 0.5) * 10);
    } else {
      // The readout gives level-0 pixels of the level-K sample (x >> K, y >> K).
      const int k = 1 << level;
      ASSERT_EQ(x % k, 0) << readout;
      ASSERT_EQ(y % k, 0) << readout;
      const LevelSampling s = level_sampling(open_store(store)->header(0), level);
      ASSERT_TRUE(s.offset_x != 0 || s.offset_y != 0) << "a filter whose phase shows";
      EXPECT_NEAR(mx, 500000 + 10 * (s.offset_x + (x / k + 0.5) * s.scale_x), 1e-3) << readout;
      EXPECT_NEAR(my, 4650000 - 10 * (s.offset_y + (y / k + 0.5) * s.scale_y), 1e-3) << readout;
    }
    EXPECT_NE(readout.find("EPSG:32633 (WGS 84 / UTM zone 33N)"), std::string::npos) << readout;
  }
}

// No panel covers a close-up, and every close-up is inside the window and
// inside the close-up panel, at the smallest supported window and a wide one.
void expect_closeups_uncovered(const std::string& input, const std::string& size, const std::string& args) {
  const std::string shot = dir() + "/layout_" + size + ".png";
  auto [rc, out] = shell(kXvfb + LENSWAVE_VIEW_BIN + " " + input + " --screenshot " + shot + " --size " + size + " " + args);
  ASSERT_EQ(rc, 0) << out;
  std::ifstream f(shot + ".json");
  const nlohmann::json j = nlohmann::json::parse(f);
  const float ww = j["window"][0], wh = j["window"][1];
  EXPECT_EQ(std::to_string(static_cast<int>(ww)) + "x" + std::to_string(static_cast<int>(wh)), size);
  ASSERT_GE(j["panels"].size(), 3u);
  ASSERT_EQ(j["closeups"].size(), 3u);
  for (const auto& c : j["closeups"]) {
    const float x = c["x"], y = c["y"], s = c["size"];
    EXPECT_GT(s, 40.f);
    EXPECT_GE(x, 0.f);
    EXPECT_GE(y, 0.f);
    EXPECT_LE(x + s, ww);
    EXPECT_LE(y + s, wh);
    for (const auto& p : j["panels"]) {
      const float px = p["x"], py = p["y"], pw = p["width"], ph = p["height"];
      const bool overlaps = x < px + pw && px < x + s && y < py + ph && py < y + s;
      if (p["name"] == "Close-ups") {
        EXPECT_TRUE(x >= px && y >= py && x + s <= px + pw && y + s <= py + ph) << "close-up at " << x << "," << y << " outside its panel";
      } else if (p["name"] != "Context") {
        EXPECT_FALSE(overlaps) << p["name"] << " covers the close-up at " << x << "," << y << " (" << size << ")";
      }
    }
  }
  // The panels themselves do not overlap.
  for (size_t a = 0; a < j["panels"].size(); ++a)
    for (size_t b = a + 1; b < j["panels"].size(); ++b) {
      const auto &p = j["panels"][a], &q = j["panels"][b];
      const bool overlaps = p["x"].get<float>() < q["x"].get<float>() + q["width"].get<float>() &&
                            q["x"].get<float>() < p["x"].get<float>() + p["width"].get<float>() &&
                            p["y"].get<float>() < q["y"].get<float>() + q["height"].get<float>() &&
                            q["y"].get<float>() < p["y"].get<float>() + p["height"].get<float>();
      EXPECT_FALSE(overlaps) << p["name"] << " and " << q["name"] << " (" << size << ")";
    }
}

TEST(Viewer, NoPanelCoversACloseup) {
  const std::string astro = std::string(LENSWAVE_SOURCE_DIR) + "/samples/astronaut.png";
  const std::string store = build_store(astro, "layout.lws");
  const std::string rois = "--roi 10,12,1 --roi 30,3,2 --roi 22,30,3";
  expect_closeups_uncovered(store, "1400x900", rois);
  expect_closeups_uncovered(store, "1024x700", rois);
  expect_closeups_uncovered(store, "1024x700", rois + " --context-level 2");
  expect_closeups_uncovered(store, "2400x1000", rois);
}

// A store of a slice range (`build --slices 2-3`) holds parts 0 and 1 for
// dataset slices 2 and 3: the viewer shows slice 3 as `lenswave roi --slice 3` does.
TEST(Viewer, SliceRangeStore) {
  const std::string store =
      build_store(std::string(LENSWAVE_SOURCE_DIR) + "/samples/head_phantom", "range.lws", "--levels 3 --slices 2-3");
  expect_closeups_match(store, "--slice 3 --context-level 3 --roi 1,2,2", 1);
  // Without --slice it starts at the middle of the slices it holds; a slice it lacks is one line.
  const std::string shot = dir() + "/range.png";
  auto [rc, out] = shell(kXvfb + LENSWAVE_VIEW_BIN + " " + store + " --screenshot " + shot + " --size 800x500");
  ASSERT_EQ(rc, 0) << out;
  std::ifstream f(shot + ".json");
  EXPECT_EQ(nlohmann::json::parse(f)["slice"].get<int>(), 3);
  auto [rc2, out2] = shell(kXvfb + LENSWAVE_VIEW_BIN + " " + store + " --slice 7 --screenshot " + shot);
  EXPECT_NE(rc2, 0);
  EXPECT_NE(out2.find("no slice 7"), std::string::npos) << out2;
}

// An image opened in the viewer is built into a private temporary folder,
// removed when the viewer exits.
TEST(Viewer, PlainImageStoreIsTemporary) {
  const std::string tmp = dir() + "/tmpdir";
  std::filesystem::create_directories(tmp);
  const std::string shot = dir() + "/plain.png";
  auto [rc, out] = shell(kXvfb + "env TMPDIR=" + tmp + " " + LENSWAVE_VIEW_BIN + " " + LENSWAVE_SOURCE_DIR +
                         "/samples/astronaut.png --screenshot " + shot + " --size 800x500 --roi 5,5,1");
  ASSERT_EQ(rc, 0) << out;
  std::ifstream f(shot + ".json");
  EXPECT_EQ(nlohmann::json::parse(f)["closeups"].size(), 1u);
  EXPECT_TRUE(std::filesystem::is_empty(tmp)) << std::filesystem::directory_iterator(tmp)->path();
  // Killed by SIGTERM while running: removed as well.
  auto [rc2, out2] = shell(kXvfb + "bash -c 'env TMPDIR=" + tmp + " " + LENSWAVE_VIEW_BIN + " " + LENSWAVE_SOURCE_DIR +
                           "/samples/astronaut.png --state-file " + dir() + "/plain_state.json & pid=$!; "
                           "ok=; for i in $(seq 400); do grep -q busy.:false " + dir() + "/plain_state.json 2>/dev/null && ok=1 && break; sleep 0.05; done; "
                           "[ -n \"$ok\" ] || { echo \"timed out: not idle within 20 s: $(cat " + dir() + "/plain_state.json)\"; kill $pid; exit 1; }; "
                           "ls " + tmp + "/*/astronaut.lws; kill $pid; wait $pid'");
  ASSERT_EQ(out2.find("timed out"), std::string::npos) << out2;
  EXPECT_NE(out2.find("astronaut.lws"), std::string::npos) << out2;  // it was there while running
  EXPECT_TRUE(std::filesystem::is_empty(tmp)) << out2;
}

// --bench-frames on a store whose tiles are damaged: a clear error, not a hang.
TEST(Viewer, BenchFramesEndsOnABadSlice) {
  const std::string store = build_store(std::string(LENSWAVE_SOURCE_DIR) + "/samples/head_phantom", "damaged.lws", "--levels 3");
  {
    // Every coded tile (from byte 16 up to the index, whose offset the
    // trailer gives) overwritten; the index and trailer stay valid.
    std::fstream f(store, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(-32, std::ios::end);
    uint64_t index_offset = 0;
    f.read(reinterpret_cast<char*>(&index_offset), 8);
    ASSERT_GT(index_offset, 16u);
    const std::string junk(index_offset - 16, '\x5a');
    f.seekp(16);
    f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
  }
  auto [rc, out] = shell(kXvfb + "timeout 120 " + LENSWAVE_VIEW_BIN + " " + store + " --bench-frames 10");
  EXPECT_NE(rc, 0);
  EXPECT_NE(rc, 124) << "timed out: " << out;
  EXPECT_NE(out.find("lenswave-view: "), std::string::npos) << out;
  EXPECT_NE(out.find("damaged.lws"), std::string::npos) << out;
}

// Display interpolation: a close-up drawn larger than its samples shows, at
// each screen pixel, the mapped value of the nearest sample, or (linear)
// the mapped bilinear blend of the values of the four samples around it.
void expect_interpolation(const std::string& store, bool linear) {
  const std::string shot = dir() + (linear ? "/linear.png" : "/nearest.png");
  auto [rc, out] = shell(kXvfb + LENSWAVE_VIEW_BIN + " " + store + " --screenshot " + shot + " --size 1400x900 " +
                         "--context-level 3 --roi 30,30,1 --interpolation " + (linear ? "linear" : "nearest"));
  ASSERT_EQ(rc, 0) << out;
  std::ifstream f(shot + ".json");
  const nlohmann::json j = nlohmann::json::parse(f);
  EXPECT_EQ(j["display"]["interpolation"], linear ? "linear" : "nearest");
  viewer::DisplaySettings d;
  d.low = j["display"]["low"];
  d.high = j["display"]["high"];
  d.gamma = j["display"]["gamma"];
  const auto& c = j["closeups"][0];
  const float x0 = c["x"], y0 = c["y"], size = c["size"];
  const int n = c["samples"];
  ASSERT_GT(size, 1.5f * n);  // drawn larger than its samples
  const std::string roi = dir() + "/interp_roi.exr";
  auto [rc2, out2] = shell(std::string(LENSWAVE_BIN) + " roi " + store + " --context-level 3 --at 30,30 --levels 1 -o " + roi);
  ASSERT_EQ(rc2, 0) << out2;
  const Image w = read_image(roi);
  const Image screen = read_image(shot);
  const auto value = [&](int x, int y, int ch) { return w.plane(ch)[std::clamp(y, 0, n - 1) * n + std::clamp(x, 0, n - 1)]; };
  int worst = 0, checked = 0;
  for (int py = static_cast<int>(y0) + 1; py < static_cast<int>(y0 + size) - 1; ++py)
    for (int px = static_cast<int>(x0) + 1; px < static_cast<int>(x0 + size) - 1; ++px) {
      const float u = (px + 0.5f - x0) / size * n, v = (py + 0.5f - y0) / size * n;
      float v3[3];
      if (!linear) {
        // Skip pixels whose centre is within a hair of a sample edge.
        if (std::fabs(u - std::round(u)) < 0.05f || std::fabs(v - std::round(v)) < 0.05f) continue;
        for (int ch = 0; ch < 3; ++ch) v3[ch] = value(static_cast<int>(u), static_cast<int>(v), ch);
      } else {
        // The shader blends the raw values, then maps the blend.
        const float qx = u - 0.5f, qy = v - 0.5f;
        const int ix = static_cast<int>(std::floor(qx)), iy = static_cast<int>(std::floor(qy));
        const float fx = qx - ix, fy = qy - iy;
        for (int ch = 0; ch < 3; ++ch)
          v3[ch] = (1 - fy) * ((1 - fx) * value(ix, iy, ch) + fx * value(ix + 1, iy, ch)) +
                   fy * ((1 - fx) * value(ix, iy + 1, ch) + fx * value(ix + 1, iy + 1, ch));
      }
      const auto rgb = viewer::display_rgb(v3, 3, d);
      const float want[3] = {static_cast<float>(rgb[0]), static_cast<float>(rgb[1]), static_cast<float>(rgb[2])};
      for (int ch = 0; ch < 3; ++ch)
        worst = std::max(worst, static_cast<int>(std::lround(std::fabs(
                                    screen.plane(ch)[static_cast<size_t>(py) * screen.width + px] - want[ch]))));
      ++checked;
    }
  EXPECT_GT(checked, n * n);
  // Nearest: the mapped sample exactly. Linear: the blend's float weights
  // (llvmpipe's) against ours, at a value's rounding edge.
  EXPECT_LE(worst, linear ? 1 : 0) << (linear ? "linear" : "nearest");
}

TEST(Viewer, DisplayInterpolation) {
  const std::string store = build_store(std::string(LENSWAVE_SOURCE_DIR) + "/samples/astronaut.png", "interp.lws", "--levels 4");
  expect_interpolation(store, false);
  expect_interpolation(store, true);
  // Between samples, linear is not nearest.
  const Image a = read_image(dir() + "/nearest.png"), b = read_image(dir() + "/linear.png");
  std::ifstream f(dir() + "/linear.png.json");
  const auto c = nlohmann::json::parse(f)["closeups"][0];
  const int x0 = static_cast<int>(c["x"].get<float>()), y0 = static_cast<int>(c["y"].get<float>());
  const int size = static_cast<int>(c["size"].get<float>());
  int differ = 0;
  for (int y = y0; y < y0 + size; ++y)
    for (int x = x0; x < x0 + size; ++x)
      differ += a.plane(0)[static_cast<size_t>(y) * a.width + x] != b.plane(0)[static_cast<size_t>(y) * b.width + x];
  EXPECT_GT(differ, size * size / 4);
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

// --- Comparison cells (pinned slice, swipe, A - B), pixel for pixel ---

// The head phantom (32 slices, 16-bit) at context level 2 (64x64), shared
// by the comparison tests.
std::string phantom_store() {
  return build_store(std::string(LENSWAVE_SOURCE_DIR) + "/samples/head_phantom", "compare.lws", "--levels 3");
}

// Two close-ups at r = 1 (64x64 samples at level 1), one screen pixel per
// sample, viridis with auto contrast; `extra` adds session fields.
nlohmann::json phantom_session(const std::string& store, const nlohmann::json& extra) {
  nlohmann::json s = {{"store", store},
                      {"slice", 5},
                      {"context_level", 2},
                      {"one_to_one", true},
                      {"windows", {{{"x", 16}, {"y", 14}, {"levels_up", 1}}, {{"x", 26}, {"y", 20}, {"levels_up", 1}}}},
                      {"display", {{"auto_contrast", true}, {"colormap", "viridis"}}}};
  s.update(extra);
  return s;
}

struct Shot {
  nlohmann::json layout;
  Image screen;
  viewer::DisplaySettings display;  // as the layout JSON gives it
};

Shot screenshot_of(const nlohmann::json& session, const std::string& name, const std::string& args = "") {
  const std::string path = dir() + "/" + name + ".session.json", shot = dir() + "/" + name + ".png";
  std::ofstream(path) << session.dump(2) << "\n";
  auto [rc, out] = shell(kXvfb + LENSWAVE_VIEW_BIN + " --session " + path + " --screenshot " + shot + " --size 1500x900 " + args);
  EXPECT_EQ(rc, 0) << out;
  Shot s;
  std::ifstream f(shot + ".json");
  s.layout = nlohmann::json::parse(f);
  s.screen = read_image(shot);
  s.display.low = s.layout["display"]["low"];
  s.display.high = s.layout["display"]["high"];
  s.display.gamma = s.layout["display"]["gamma"];
  s.display.colormap = s.layout["display"]["colormap"];
  return s;
}

// `lenswave roi` of close-up `c` of the layout JSON, on dataset slice `slice`.
Image roi_of(const std::string& store, const nlohmann::json& layout, const nlohmann::json& c, int slice) {
  const std::string roi = dir() + "/cmp_roi.exr";
  auto [rc, out] = shell(std::string(LENSWAVE_BIN) + " roi " + store + " --slice " + std::to_string(slice) + " --context-level " +
                         std::to_string(layout["context_level"].get<int>()) + " --at " + std::to_string(c["window"][0].get<int>()) +
                         "," + std::to_string(c["window"][1].get<int>()) + " --levels " +
                         std::to_string(c["levels_up"].get<int>()) + " -o " + roi);
  EXPECT_EQ(rc, 0) << out;
  return read_image(roi);
}

// The n x n screen cell at `cell` (one pixel per sample) shows value(x, y)
// of a one-channel image through `d`, exactly, in the columns `use` keeps;
// a value on a rounding edge is skipped, as in expect_closeups_match.
// Returns how many samples were checked.
int expect_cell(const Shot& shot, const nlohmann::json& cell, int n, const std::function<float(int, int)>& value,
                const viewer::DisplaySettings& d, const std::function<bool(int)>& use = nullptr) {
  const int x0 = static_cast<int>(cell["x"].get<float>()), y0 = static_cast<int>(cell["y"].get<float>());
  EXPECT_EQ(cell["size"].get<float>(), static_cast<float>(n)) << cell;
  EXPECT_EQ(cell["x"].get<float>(), static_cast<float>(x0)) << cell;
  int worst = 0, edges = 0, checked = 0;
  std::string where;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      if (use && !use(x)) continue;
      const float v = value(x, y);
      const float level = viewer::display_level(v, d);
      if (std::fabs(level - std::floor(level) - 0.5f) < 1e-3f) {
        ++edges;
        continue;
      }
      ++checked;
      const auto want = viewer::display_rgb(&v, 1, d);
      for (int ch = 0; ch < 3; ++ch) {
        const int got = static_cast<int>(shot.screen.plane(ch)[static_cast<size_t>(y0 + y) * shot.screen.width + x0 + x]);
        const int off = std::abs(got - static_cast<int>(want[ch]));
        if (off > worst)
          where = "sample " + std::to_string(x) + "," + std::to_string(y) + " channel " + std::to_string(ch) + " value " +
                  std::to_string(v) + ": screen " + std::to_string(got) + ", expected " + std::to_string(want[ch]);
        worst = std::max(worst, off);
      }
    }
  EXPECT_EQ(worst, 0) << cell["kind"] << " cell at " << x0 << "," << y0 << ", " << where;
  EXPECT_LT(edges * 20, n * n) << edges << " of " << n * n << " samples on a rounding edge";
  return checked;
}

const nlohmann::json* comparison(const nlohmann::json& layout, const std::string& kind) {
  for (const auto& c : layout["comparisons"])
    if (c["kind"] == kind) return &c;
  return nullptr;
}

// A - B of two close-ups: close-up A's reconstruction minus B's, sample by
// sample (DifferenceImage), shown through the session's colormap with
// limits -L..L, L = max |A - B|, and gamma 1.
TEST(Viewer, DifferenceCellIsAMinusB) {
  const std::string store = phantom_store();
  const Shot shot = screenshot_of(phantom_session(store, {{"difference", {1, 0}}}), "difference");
  const auto& j = shot.layout;
  ASSERT_EQ(j["closeups"].size(), 2u);
  ASSERT_EQ(j["comparisons"].size(), 1u) << j["comparisons"];
  const nlohmann::json* cell = comparison(j, "difference");
  ASSERT_NE(cell, nullptr);
  EXPECT_EQ((*cell)["a"], 1);
  EXPECT_EQ((*cell)["b"], 0);
  const Image a = roi_of(store, j, j["closeups"][1], 5), b = roi_of(store, j, j["closeups"][0], 5);
  const int n = a.width;
  ASSERT_EQ(n, 64);
  float limit = 0;
  for (int k = 0; k < n * n; ++k) limit = std::max(limit, std::fabs(a.plane(0)[k] - b.plane(0)[k]));
  ASSERT_GT(limit, 100.f);  // the two windows differ
  const float shown = (*cell)["limits"][1];
  EXPECT_EQ((*cell)["limits"][0].get<float>(), -shown);
  EXPECT_NEAR(shown, limit, 1e-4f * limit);
  viewer::DisplaySettings d = shot.display;
  d.low = -shown;
  d.high = shown;
  d.gamma = 1;
  EXPECT_GT(expect_cell(shot, *cell, n, [&](int x, int y) { return a.plane(0)[y * n + x] - b.plane(0)[y * n + x]; }, d),
            n * n * 9 / 10);
}

// The swipe: close-up A's pixels left of the divider, B's right of it, each
// at its own sample position (the cell is A and B cut at `at`).
TEST(Viewer, SwipeCellShowsALeftAndBRight) {
  const std::string store = phantom_store();
  const Shot shot = screenshot_of(phantom_session(store, {{"swipe", {0, 1, 0.375}}}), "swipe");
  const auto& j = shot.layout;
  ASSERT_EQ(j["comparisons"].size(), 1u) << j["comparisons"];
  const nlohmann::json* cell = comparison(j, "swipe");
  ASSERT_NE(cell, nullptr);
  EXPECT_EQ((*cell)["a"], 0);
  EXPECT_EQ((*cell)["b"], 1);
  const Image a = roi_of(store, j, j["closeups"][0], 5), b = roi_of(store, j, j["closeups"][1], 5);
  const int n = a.width;
  const float x0 = (*cell)["x"], divider = (*cell)["divider"];
  EXPECT_FLOAT_EQ(divider, x0 + 0.375f * n);
  // The divider line (2 px, white) covers about a pixel either side of it.
  const auto left = [&](int x) { return x0 + x + 1 < divider - 2; };
  const auto right = [&](int x) { return x0 + x > divider + 2; };
  int differ = 0;
  for (int k = 0; k < n * n; ++k) differ += std::fabs(a.plane(0)[k] - b.plane(0)[k]) > 50;
  ASSERT_GT(differ, n * n / 4);  // A and B look different, so a swap shows
  const int l = expect_cell(shot, *cell, n, [&](int x, int y) { return a.plane(0)[y * n + x]; }, shot.display, left);
  const int r = expect_cell(shot, *cell, n, [&](int x, int y) { return b.plane(0)[y * n + x]; }, shot.display, right);
  EXPECT_GT(l, n * 15);
  EXPECT_GT(r, n * 30);
}

// A window pinned to slice 20: its pinned cell is the close-up reconstructed
// from slice 20 whatever the current slice, the live close-up follows the
// current slice, and the cell beside them is live minus pinned.
TEST(Viewer, PinnedCellKeepsItsSlice) {
  const std::string store = phantom_store();
  nlohmann::json session = phantom_session(store, nlohmann::json::object());
  session["windows"] = {{{"x", 16}, {"y", 14}, {"levels_up", 1}, {"pinned", 20}}};
  Image pinned;
  for (const int slice : {5, 12}) {
    SCOPED_TRACE("slice " + std::to_string(slice));
    const Shot shot = screenshot_of(session, "pinned" + std::to_string(slice), "--slice " + std::to_string(slice));
    const auto& j = shot.layout;
    ASSERT_EQ(j["slice"].get<int>(), slice);
    ASSERT_EQ(j["closeups"].size(), 1u);
    ASSERT_EQ(j["comparisons"].size(), 2u) << j["comparisons"];
    const nlohmann::json *pin = comparison(j, "pinned"), *diff = comparison(j, "pinned_difference");
    ASSERT_NE(pin, nullptr);
    ASSERT_NE(diff, nullptr);
    EXPECT_EQ((*pin)["slice"], 20);
    EXPECT_EQ((*pin)["window"], 0);
    const Image live = roi_of(store, j, j["closeups"][0], slice);
    if (slice == 5) pinned = roi_of(store, j, j["closeups"][0], 20);
    const int n = live.width;
    int differ = 0;
    for (int k = 0; k < n * n; ++k) differ += std::fabs(live.plane(0)[k] - pinned.plane(0)[k]) > 50;
    ASSERT_GT(differ, n * n / 10);  // the slices look different, so showing the wrong one shows
    expect_cell(shot, j["closeups"][0], n, [&](int x, int y) { return live.plane(0)[y * n + x]; }, shot.display);
    expect_cell(shot, *pin, n, [&](int x, int y) { return pinned.plane(0)[y * n + x]; }, shot.display);
    // Live minus pinned, limits -L..L.
    float limit = 0;
    for (int k = 0; k < n * n; ++k) limit = std::max(limit, std::fabs(live.plane(0)[k] - pinned.plane(0)[k]));
    const float shown = (*diff)["limits"][1];
    EXPECT_NEAR(shown, limit, 1e-4f * limit);
    viewer::DisplaySettings d = shot.display;
    d.low = -shown;
    d.high = shown;
    d.gamma = 1;
    expect_cell(shot, *diff, n, [&](int x, int y) { return live.plane(0)[y * n + x] - pinned.plane(0)[y * n + x]; }, d);
  }
}

}  // namespace
}  // namespace lw

namespace lw {
namespace {

// --- Defaults and the tiled context ---

// A volume opened with no options: its middle slice, the context level that
// fits the panel, one close-up at the centre (its pixels are `lenswave roi`'s
// of that window), and limits that are the 0.5% / 99.5% percentiles of the
// shown channel of the context.
TEST(Viewer, VolumeOpensAtItsMiddleSliceWithOneCloseup) {
  const std::string store = phantom_store();  // 32 slices of 256x256, 3 levels
  const std::string shot = dir() + "/defaults.png";
  auto [rc, out] = shell(kXvfb + LENSWAVE_VIEW_BIN + " " + store + " --screenshot " + shot);
  ASSERT_EQ(rc, 0) << out;
  std::ifstream f(shot + ".json");
  const nlohmann::json j = nlohmann::json::parse(f);
  EXPECT_EQ(j["slice"].get<int>(), 16);
  EXPECT_EQ(j["context_level"].get<int>(), 2);  // 64x64: fits; finer than 2 would leave no levels for close-ups
  ASSERT_EQ(j["closeups"].size(), 1u);
  const int cw = j["context_size"][0], ch = j["context_size"][1];
  EXPECT_EQ(j["closeups"][0]["window"][0].get<int>(), (cw - 32) / 2);
  EXPECT_EQ(j["closeups"][0]["window"][1].get<int>(), (ch - 32) / 2);
  EXPECT_FALSE(j["closeups"][0]["approximate"].get<bool>());
  // The limits: percentiles of the context of slice 16 (the overview is the context level here).
  EXPECT_EQ(j["overview_level"].get<int>(), 2);
  const auto reader = open_store(store);
  const PartHeader& h = reader->header(16);
  const Image level = reconstruct_level(*reader, 16, 2);
  EXPECT_FLOAT_EQ(j["display"]["low"].get<float>(), std::max(viewer::percentile(level.planes, 0.5f), h.value_min));
  EXPECT_FLOAT_EQ(j["display"]["high"].get<float>(), std::min(viewer::percentile(level.planes, 99.5f), h.value_max));
  EXPECT_LT(j["display"]["low"].get<float>(), j["display"]["high"].get<float>());
  // The close-up shows `lenswave roi` of its window, through those limits.
  expect_closeups_match(store, "", 1);
}

// Auto contrast takes the shown channels only: channel 1 of an image whose
// channel 0 is dark and channel 2 bright gets channel 1's percentiles.
TEST(Viewer, AutoContrastOfTheShownChannelsOnly) {
  const std::string input = dir() + "/three_bands.png";
  Image img = test::noise_image(96, 80, {"R", "G", "B"}, PixelType::kUInt8, 11);
  const size_t n = static_cast<size_t>(img.width) * img.height;
  for (size_t k = 0; k < n; ++k) {
    img.planes[k] = std::fmod(img.planes[k], 20.f);                       // 0..19
    img.planes[n + k] = 100 + std::fmod(img.planes[n + k], 50.f);         // 100..149
    img.planes[2 * n + k] = 230 + std::fmod(img.planes[2 * n + k], 25.f);  // 230..254
  }
  write_image(input, img, PixelType::kUInt8);
  const std::string store = build_store(input, "three_bands.lws", "--color none --levels 3");
  const std::string shot = dir() + "/bands.png";
  auto [rc, out] = shell(kXvfb + LENSWAVE_VIEW_BIN + " " + store + " --screenshot " + shot + " --size 800x500 --channels 1");
  ASSERT_EQ(rc, 0) << out;
  std::ifstream f(shot + ".json");
  const nlohmann::json j = nlohmann::json::parse(f);
  const auto reader = open_store(store);
  const Image level = reconstruct_level(*reader, 0, j["overview_level"].get<int>());
  const std::vector<float> g(level.plane(1), level.plane(1) + static_cast<size_t>(level.width) * level.height);
  EXPECT_FLOAT_EQ(j["display"]["low"].get<float>(), std::max(viewer::percentile(g, 0.5f), reader->header(0).value_min));
  EXPECT_FLOAT_EQ(j["display"]["high"].get<float>(), std::min(viewer::percentile(g, 99.5f), reader->header(0).value_max));
  EXPECT_GT(j["display"]["low"].get<float>(), 90.f);
  EXPECT_LT(j["display"]["high"].get<float>(), 160.f);
}

// A context larger than the overview is drawn from tiles of the draw level,
// only those on screen, all decoded before a screenshot is saved; close-ups
// of it still equal `lenswave roi`.
TEST(Viewer, LargeContextIsDrawnFromTiles) {
  const std::string input = dir() + "/large.png";
  write_image(input, test::noise_image(1536, 1536, {"Y"}, PixelType::kUInt8, 5), PixelType::kUInt8);
  const std::string store = build_store(input, "large.lws", "--levels 4");
  const std::string shot = dir() + "/large_shot.png";
  auto [rc, out] = shell(kXvfb + LENSWAVE_VIEW_BIN + " " + store + " --screenshot " + shot +
                         " --size 1500x900 --context-level 1 --roi 100,200,1");
  ASSERT_EQ(rc, 0) << out;
  std::ifstream f(shot + ".json");
  const nlohmann::json j = nlohmann::json::parse(f);
  EXPECT_EQ(j["context_size"][0].get<int>(), 768);
  EXPECT_EQ(j["overview_level"].get<int>(), 2);  // 384x384 (level 1 is over 512x512 samples)
  EXPECT_EQ(j["draw_level"].get<int>(), 1);      // 768 samples in ~870 pixels: level 1 itself
  EXPECT_EQ(j["tiles_drawn"].get<int>(), 9);     // 3 x 3 tiles of 256, every one on screen
  EXPECT_EQ(j["tiles_missing"].get<int>(), 0);
  expect_closeups_match(store, "--context-level 1 --roi 700,40,1", 1);
  // With no --context-level it opens at level 2 (level 1 fits too, but close-ups want levels above), one whole image.
  auto [rc2, out2] = shell(kXvfb + LENSWAVE_VIEW_BIN + " " + store + " --screenshot " + shot + " --size 1500x900");
  ASSERT_EQ(rc2, 0) << out2;
  std::ifstream f2(shot + ".json");
  const nlohmann::json j2 = nlohmann::json::parse(f2);
  EXPECT_EQ(j2["context_level"].get<int>(), 2);
  EXPECT_EQ(j2["tiles_drawn"].get<int>(), 0);
}

// The "Open URL" field: a location that does not open leaves the store on
// screen and says why under the field, with the URL's password masked.
TEST(Viewer, OpenUrlFailureKeepsTheStore) {
  const std::string store = phantom_store();
  const std::string work = dir() + "/url";
  std::filesystem::create_directories(work);
  const std::string until =
      "await_state() { for i in $(seq 400); do grep -Eq \"$1\" state.json 2>/dev/null && return 0; sleep 0.05; done; "
      "echo \"timed out waiting for $1: $(cat state.json)\"; kill $pid; exit 1; }; ";
  // A click in the field (the state file gives where it is; clicked again
  // until the field has the keyboard), the URL typed, Return once the field
  // holds it all: the state file says each, and a loaded machine is slow to
  // take events (this once timed out with the text never typed in).
  const std::string script =
      "cd " + work + " && " + until + "(" + LENSWAVE_VIEW_BIN + " " + store +
      " --size 1400x800 --state-file state.json & pid=$!; " + kAwaitWindow + "await_state '\"url_field\":\\[[0-9]'; " +
      "xy=$(/usr/bin/python3 -c 'import json; r = json.load(open(\"state.json\"))[\"url_field\"]; print(int(r[0] + r[2] / 2), int(r[1] + r[3] / 2))'); "
      "for k in 1 2 3 4 5; do xdotool mousemove --window $W $xy; sleep 0.2; xdotool click 1; "
      "for i in $(seq 60); do grep -q '\"url_active\":true' state.json && break 2; sleep 0.05; done; done; "
      "await_state '\"url_active\":true'; "
      "xdotool type --delay 20 'file:///no/such/store.lws?token=abc'; await_state '\"url_length\":35[,}]'; "
      "xdotool key --window $W Return; "
      "await_state '\"url_error\":\"[^\"]+'; kill $pid; wait $pid)";
  std::ofstream(work + "/drive.sh") << script << "\n";
  auto [rc, out] = shell(kXvfb + "bash " + work + "/drive.sh");
  std::ifstream f(work + "/state.json");
  const nlohmann::json j = nlohmann::json::parse(f);
  const std::string why = j["url_error"];
  EXPECT_NE(why.find("no/such/store.lws"), std::string::npos) << why << out;
  EXPECT_EQ(why.find("abc"), std::string::npos) << why;
  EXPECT_EQ(why.find('\n'), std::string::npos) << why;
  EXPECT_EQ(j["slice"].get<int>(), 16);  // the phantom is still shown
}

}  // namespace
}  // namespace lw
