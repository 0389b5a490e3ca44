// The scripted modes, apart from the interactive loop: a screenshot with
// its layout JSON, and the frame bench. Both render real frames in a real
// window (under Xvfb in tests) and exit.
#include <GL/gl.h>
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unistd.h>

#include "io/image_io.h"
#include "viewer/viewer_app.h"

namespace lw::viewer {
namespace {

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// CPU seconds used so far by this process's threads: the UI thread alone
// (`rasterizer` false) or Mesa llvmpipe's rasterizer threads ("llvmpipe-N").
// Far steadier than wall time on a loaded machine, and it says which side
// a frame's time goes to. 0 where /proc is missing or GL is not llvmpipe.
double thread_cpu_s(bool rasterizer) {
  double t = 0;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/proc/self/task", ec)) {
    std::string name;
    std::getline(std::ifstream(e.path() / "comm"), name);
    if (rasterizer ? name.rfind("llvmpipe", 0) != 0 : e.path().filename() != std::to_string(getpid())) continue;
    std::string line;
    std::getline(std::ifstream(e.path() / "stat"), line);
    // Fields after "(comm) ": state is field 3, utime 14, stime 15.
    std::istringstream in(line.substr(line.rfind(')') + 2));
    std::string field;
    long ticks = 0;
    for (int i = 3; i <= 15 && in >> field; ++i)
      if (i >= 14) ticks += std::stol(field);
    t += static_cast<double>(ticks) / static_cast<double>(sysconf(_SC_CLK_TCK));
  }
  return t;
}

// A slice that is not on screen after this long is an error, not a hang.
constexpr double kSliceTimeoutS = 60;

}  // namespace

void ViewerApp::save_screenshot(const std::string& path) {
  int w, h;
  platform_.framebuffer_size(w, h);
  std::vector<unsigned char> px(static_cast<size_t>(w) * h * 3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, px.data());
  Image img;
  img.width = w;
  img.height = h;
  img.channel_names = {"R", "G", "B"};
  img.pixel_type = PixelType::kUInt8;
  img.planes.resize(px.size());
  for (int y = 0; y < h; ++y)  // GL rows run bottom-up
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c)
        img.planes[static_cast<size_t>(c) * w * h + static_cast<size_t>(y) * w + x] = px[(static_cast<size_t>(h - 1 - y) * w + x) * 3 + c];
  write_image(path, img, PixelType::kUInt8);
  save_layout(path + ".json");
}

void ViewerApp::save_layout(const std::string& path) const {
  // Where each close-up and panel is (screen pixels) and the state shown,
  // for tests and scripts.
  const Session& s = state_.session;
  nlohmann::json j;
  j["display"] = {{"low", s.display.low}, {"high", s.display.high}, {"gamma", s.display.gamma},
                  {"colormap", s.display.colormap}, {"interpolation", s.display.linear ? "linear" : "nearest"}};
  if (images_->context.ready()) j["display"]["channels"] = shown_channels(s.display, images_->context.source()->channels);
  j["readout"] = state_.readout;
  j["slice"] = s.slice;
  j["part"] = state_.part;
  j["context_level"] = s.context_level;
  const ImVec2 ds = ImGui::GetIO().DisplaySize;
  j["window"] = {static_cast<int>(ds.x), static_cast<int>(ds.y)};
  j["panels"] = nlohmann::json::array();
  for (const auto& [name, r] : panels_)
    j["panels"].push_back({{"name", name}, {"x", r.x}, {"y", r.y}, {"width", r.width}, {"height", r.height}});
  j["closeups"] = nlohmann::json::array();
  for (size_t i = 0; i < images_->closeups.size() && i < s.windows.size(); ++i) {
    const RoiRequest r = request_of(s.windows[i]);
    const DisplaySettings d = display_of(s.windows[i]);
    const Rect& c = images_->closeups[i]->drawn;
    j["closeups"].push_back({{"x", c.x}, {"y", c.y}, {"size", c.width}, {"window", {r.x, r.y}},
                             {"levels_up", r.levels_up}, {"samples", kWindowSize << r.levels_up},
                             {"keep", s.windows[i].keep}, {"pinned", s.windows[i].pinned},
                             {"limits", {d.low, d.high}}, {"approximate", images_->closeups[i]->approximate}});
  }
  // The comparison cells drawn (0-based close-up indices, dataset slices).
  j["comparisons"] = nlohmann::json::array();
  for (const ComparisonCell& c : comparisons_) {
    nlohmann::json o = {{"x", c.drawn.x}, {"y", c.drawn.y}, {"size", c.drawn.width}};
    const QueryWindow& w = s.windows[c.window];
    switch (c.kind) {
      case ComparisonCell::kPinned:
        o.update({{"kind", "pinned"}, {"window", c.window}, {"slice", w.pinned}});
        break;
      case ComparisonCell::kPinnedDifference:
        o.update({{"kind", "pinned_difference"}, {"window", c.window}, {"slice", w.pinned}, {"limits", {-c.limit, c.limit}}});
        break;
      case ComparisonCell::kSwipe:
        o.update({{"kind", "swipe"}, {"a", s.swipe_a}, {"b", s.swipe_b}, {"at", s.swipe_at}, {"divider", c.divider}});
        break;
      case ComparisonCell::kDifference:
        o.update({{"kind", "difference"}, {"a", s.diff_a}, {"b", s.diff_b}, {"limits", {-c.limit, c.limit}}});
        break;
    }
    j["comparisons"].push_back(o);
  }
  const ContextExtent e = extent();
  j["context_size"] = {e.width, e.height};
  // The levels drawn: the overview under the tiles of the draw level.
  j["overview_level"] = images_->overview_level;
  j["draw_level"] = images_->draw_level;
  j["tiles_drawn"] = images_->tile_draws.size();
  j["tiles_missing"] = images_->tiles_missing;
  if (store_) j["units"] = store_->units.name;
  std::ofstream(path) << j.dump(2) << "\n";
}

int ViewerApp::screenshot(const std::string& path) {
  wait_for_build();
  if (!store_) throw std::runtime_error(state_.error.empty() ? "nothing to show: give a store" : state_.error);
  platform_.set_vsync(false);
  // Frames until every image is in and the layout has settled: the only
  // place the viewer waits for a reconstruction (complete, final pixels).
  const auto complete = [&] {
    if (images_->tiles_missing > 0 || !images_->context.ready()) return false;
    for (const auto& c : images_->closeups)
      if (c->approximate) return false;
    return true;
  };
  for (int i = 0;; ++i) {
    platform_.wait_events(0);
    draw_frame();
    platform_.render(fills_);
    if (i >= 5 && (complete() || i >= 60)) break;
    platform_.swap();
    store_->service->wait_idle();
  }
  if (!state_.error.empty()) throw std::runtime_error(state_.error);
  save_screenshot(path);
  return 0;
}

int ViewerApp::bench(int frames) {
  wait_for_build();
  if (!store_) throw std::runtime_error(state_.error.empty() ? "nothing to show: give a store" : state_.error);
  platform_.set_vsync(false);
  Session& s = state_.session;
  if (s.context_level < 3) set_level(std::min(3, levels()));
  if (s.context_level < 3) throw std::runtime_error("--bench-frames needs a store with at least 3 levels");
  // Eight windows at r = 3 on a grid over the context.
  s.windows.clear();
  const ContextExtent c = extent();
  for (int i = 0; i < 8; ++i)
    s.windows.push_back({(i % 4) * std::max(0, c.width - kWindowSize) / 3, (i / 4) * std::max(0, c.height - kWindowSize), 3});
  clamp_windows(s.windows, c);
  sync_closeups();
  ReconstructionService& service = *store_->service;
  const auto frame = [&] {
    platform_.wait_events(0);
    draw_frame();
    platform_.render(fills_);
    platform_.swap();
    if (!state_.error.empty()) throw std::runtime_error(state_.error);  // a slice that cannot be shown
  };
  // Two figures. Frame time: one UI frame per slice step, as when the
  // wheel turns once per frame; reconstruction runs on the workers and
  // close-ups fill in when ready (the UI never waits). Completion: from the
  // slice change until its context and all close-ups are on screen.
  const auto slice_ready = [&] {
    if (images_->context.source() != service.context(state_.part, images_->overview_level) || images_->tiles_missing > 0)
      return false;
    for (size_t i = 0; i < images_->closeups.size(); ++i)
      if (images_->closeups[i]->image.source() != service.closeup(state_.part, closeup_of(s.windows[i]))) return false;
    return images_->context.source() != nullptr;
  };
  std::vector<double> ms, done_ms;
  const double ui0 = thread_cpu_s(false), gl0 = thread_cpu_s(true);
  for (int f = 0; f < frames + 2; ++f) {
    const double t0 = now_s();
    state_.part = f % parts();
    frame();
    glFinish();
    if (f >= 2) ms.push_back((now_s() - t0) * 1000.0);  // the first two warm up
  }
  const double ui_ms = (thread_cpu_s(false) - ui0) * 1000.0 / (frames + 2), gl_ms = (thread_cpu_s(true) - gl0) * 1000.0 / (frames + 2);
  for (int f = 0; f < std::min(frames, 20); ++f) {
    const double t0 = now_s();
    state_.part = (f + frames) % parts();
    do {
      frame();
      if (now_s() - t0 > kSliceTimeoutS) {
        char msg[160];
        std::snprintf(msg, sizeof msg, "--bench-frames: slice %d was not on screen after %.0f s", s.slice, kSliceTimeoutS);
        throw std::runtime_error(msg);
      }
    } while (!slice_ready());
    glFinish();
    done_ms.push_back((now_s() - t0) * 1000.0);
  }
  std::sort(done_ms.begin(), done_ms.end());
  std::sort(ms.begin(), ms.end());
  const double median = ms[ms.size() / 2], p95 = ms[std::min(ms.size() - 1, static_cast<size_t>(ms.size() * 0.95))];
  const PartHeader& h = store_->reader->header(0);
  std::printf("median %.1f ms, p95 %.1f ms  (%d frames, %dx%d slices, context level %d, 8 windows at r=3)\n", median, p95,
              frames, h.original_width, h.original_height, s.context_level);
  std::printf("CPU per frame: UI thread %.1f ms, llvmpipe rasterizer threads %.1f ms\n", ui_ms, gl_ms);
  std::printf("slice complete (context and 8 close-ups on screen): median %.1f ms, p95 %.1f ms\n",
              done_ms[done_ms.size() / 2], done_ms[std::min(done_ms.size() - 1, static_cast<size_t>(done_ms.size() * 0.95))]);
  return 0;
}

}  // namespace lw::viewer
