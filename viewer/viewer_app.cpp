// [SECTION] index
//   setup and teardown ........ ViewerApp(), ~ViewerApp(), open*
//   state ..................... levels, windows, requests
//   panels .................... context, close-ups, controls, help
//   input ..................... handle_keys, mouse in draw_context_panel
//   loops ..................... run, screenshot, bench
#include "viewer/viewer_app.h"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>

#include "io/image_io.h"
#include "io/io_error.h"
#include "io/store_build.h"
#include "wavelet/parallel.h"

namespace lw::viewer {
namespace {

std::string glfw_error;
void on_glfw_error(int, const char* what) { glfw_error = what; }

const ImU32 kColors[] = {IM_COL32(255, 80, 80, 255),  IM_COL32(80, 200, 255, 255), IM_COL32(120, 230, 90, 255),
                         IM_COL32(255, 200, 40, 255), IM_COL32(220, 110, 255, 255), IM_COL32(255, 140, 60, 255),
                         IM_COL32(60, 255, 200, 255), IM_COL32(255, 255, 255, 255)};
ImU32 color_of(int i) { return kColors[i % 8]; }

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

}  // namespace

void drop_callback(GLFWwindow* w, int count, const char** paths) {
  auto* app = static_cast<ViewerApp*>(glfwGetWindowUserPointer(w));
  if (count > 0) app->pending_drop_ = paths[0];
}

// Key presses are queued as they arrive (ImGui 1.86 only sees key state
// once per frame, and a quick tap can fall between two frames).
void key_callback(GLFWwindow* w, int key, int, int action, int) {
  auto* app = static_cast<ViewerApp*>(glfwGetWindowUserPointer(w));
  if (action == GLFW_PRESS || action == GLFW_REPEAT) app->pending_keys_.push_back(key);
}

// --- setup and teardown ---

ViewerApp::ViewerApp(const ViewerOptions& o) : options_(o) {
  glfwSetErrorCallback(on_glfw_error);
  if (!glfwInit()) throw std::runtime_error("cannot start GLFW (" + glfw_error + "); is there a display? try xvfb-run");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, o.hidden ? GLFW_FALSE : GLFW_TRUE);
  window_ = glfwCreateWindow(o.width, o.height, "Lenswave", nullptr, nullptr);
  if (!window_) {
    glfwTerminate();
    throw std::runtime_error("cannot create an OpenGL 3.3 core window (" + glfw_error + ")");
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(1);
  glfwSetWindowUserPointer(window_, this);
  glfwSetDropCallback(window_, drop_callback);
  glfwSetKeyCallback(window_, key_callback);  // before ImGui, which chains to it
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // layout is ours, not a file in the cwd
  ImGui::StyleColorsDark();
  ImGui::GetStyle().Colors[ImGuiCol_WindowBg].w = 1.f;  // opaque panels: less blending for a software GL
  ImGui_ImplGlfw_InitForOpenGL(window_, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  pass_ = std::make_unique<DisplayPass>();

  if (!o.session.empty()) {
    session_ = load_session(o.session);
    keep_display_ = true;
  }
  const std::string path = !o.store.empty() ? o.store : session_.store;
  if (!path.empty()) {
    try {
      open(path);
    } catch (const std::exception& e) {
      error_ = e.what();
    }
  }
  if (o.slice >= 0) session_.slice = o.slice;
  if (store_ && o.context_level >= 0) set_context_level(o.context_level);
  if (!o.windows.empty()) session_.windows = o.windows;  // in samples of that level
  if (!o.colormap.empty()) {
    colormap_table(o.colormap);  // validates the name
    session_.display.colormap = o.colormap;
  }
  if (o.one_to_one) session_.one_to_one = true;
  if (store_) {
    session_.slice = std::clamp(session_.slice, 0, slices() - 1);
    clamp_windows();
  }
}

ViewerApp::~ViewerApp() {
  service_.reset();
  closeups_.clear();
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  pass_.reset();
  if (window_) glfwDestroyWindow(window_);
  glfwTerminate();
}

void ViewerApp::open(const std::string& path) {
  try {
    open_store(path);
    return;
  } catch (const IoError& e) {
    // Not a store: maybe a plain image (or stack) to build on the fly.
    if (std::string(e.what()).find("not a Lenswave store") == std::string::npos &&
        std::string(e.what()).find("cannot read OpenEXR") == std::string::npos)
      throw;
  }
  const std::string tmp = "/tmp/lenswave-view-" + std::to_string(getpid()) + "-" +
                          std::to_string(static_cast<long long>(now_s() * 1000)) + ".lws";
  status_ = "building " + path + " ...";
  building_ = std::async(std::launch::async, [path, tmp] {
    StoreBuildOptions b;
    build_store(*open_slices({path}), tmp, b);
    return tmp;
  });
}

void ViewerApp::poll_async_build() {
  if (!building_.valid() || building_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
  try {
    open_store(building_.get());
    status_.clear();
  } catch (const std::exception& e) {
    error_ = e.what();
    status_.clear();
  }
}

void ViewerApp::open_store(const std::string& path) {
  auto store = std::make_shared<const StoreReader>(path);
  service_.reset();
  store_ = std::move(store);
  // One core stays with the UI thread (and a software GL driver's threads):
  // on 2 cores, two workers made frames jitter between 7 and 18 ms.
  service_ = std::make_unique<ReconstructionService>(store_, std::max(1, hardware_threads() - 1));
  session_.store = path;
  const PartHeader& h = store_->header(0);
  if (session_.context_level < 0 || session_.context_level > h.levels)
    session_.context_level = std::min(h.levels, 2);
  session_.slice = std::clamp(session_.slice, 0, slices() - 1);
  contrast_source_.reset();
  // A loaded session keeps its display; otherwise start from the data range.
  if (h.value_max > h.value_min && !session_.auto_contrast && !keep_display_) {
    session_.display.low = h.value_min;
    session_.display.high = h.value_max;
  }
  keep_display_ = false;
  zoom_ = 1;
  center_ = glm::vec2(context_width(), context_height()) * 0.5f;
  clamp_windows();
}

// --- state ---

int ViewerApp::levels() const { return store_ ? store_->header(0).levels : 0; }
int ViewerApp::slices() const { return store_ ? store_->slices() : 0; }
int ViewerApp::context_width() const {
  if (!store_) return 0;
  const PartHeader& h = store_->header(0);
  const int d = session_.context_level;
  return h.fit == Fit::kPad ? (h.original_width + (1 << d) - 1) >> d : h.padded_width >> d;
}
int ViewerApp::context_height() const {
  if (!store_) return 0;
  const PartHeader& h = store_->header(0);
  const int d = session_.context_level;
  return h.fit == Fit::kPad ? (h.original_height + (1 << d) - 1) >> d : h.padded_height >> d;
}

RoiRequest ViewerApp::request_of(const QueryWindow& w) const {
  return {session_.context_level, w.x, w.y, kWindowSize, kWindowSize, std::min(w.levels_up, session_.context_level)};
}

void ViewerApp::set_context_level(int d) {
  d = std::clamp(d, 0, levels());
  if (d == session_.context_level) return;
  // Windows keep their centre at level 0 and stay 32x32 samples of the new level.
  for (QueryWindow& w : session_.windows) {
    const double cx = (w.x + kWindowSize / 2.0) * std::ldexp(1.0, session_.context_level);
    const double cy = (w.y + kWindowSize / 2.0) * std::ldexp(1.0, session_.context_level);
    w.x = static_cast<int>(std::lround(cx / std::ldexp(1.0, d) - kWindowSize / 2.0));
    w.y = static_cast<int>(std::lround(cy / std::ldexp(1.0, d) - kWindowSize / 2.0));
  }
  center_ *= static_cast<float>(std::ldexp(1.0, session_.context_level - d));
  session_.context_level = d;
  contrast_source_.reset();
  clamp_windows();
}

void ViewerApp::clamp_windows() {
  // Windows cannot leave the image, and r cannot exceed d.
  const int cw = context_width(), ch = context_height();
  for (QueryWindow& w : session_.windows) {
    w.x = std::clamp(w.x, 0, std::max(0, cw - kWindowSize));
    w.y = std::clamp(w.y, 0, std::max(0, ch - kWindowSize));
    w.levels_up = std::clamp(w.levels_up, 0, session_.context_level);
  }
  while (closeups_.size() < session_.windows.size()) closeups_.push_back(std::make_unique<CloseupSlot>());
  closeups_.resize(session_.windows.size());
}

void ViewerApp::request_images() {
  if (!service_) return;
  const int s = session_.slice, d = session_.context_level;
  service_->focus(s, 2);
  const bool fits = context_width() >= kWindowSize && context_height() >= kWindowSize;
  context_image_.update(service_->context(s, d), session_.display, *pass_);
  std::vector<CloseupRequest> reqs;
  for (size_t i = 0; i < session_.windows.size(); ++i) {
    if (!fits) break;
    reqs.push_back(closeup_of(session_.windows[i]));
    closeups_[i]->image.update(service_->closeup(s, reqs.back()), session_.display, *pass_);
  }
  // Neighbouring slices next, so scrubbing finds them ready.
  for (int ds : {1, -1, 2}) {
    const int n = s + ds;
    if (n >= 0 && n < slices()) service_->prefetch(n, d, reqs);
  }
  const std::string err = service_->take_error();
  if (!err.empty()) error_ = err;
  // Auto contrast and histogram follow the context image.
  const auto& ctx = context_image_.source();
  if (ctx && ctx != contrast_source_) {
    contrast_source_ = ctx;
    const PartHeader& h = store_->header(std::clamp(s, 0, slices() - 1));
    hist_lo_ = h.value_min;
    hist_hi_ = h.value_max > h.value_min ? h.value_max : h.value_min + 1;
    histogram_ = histogram(ctx->data, hist_lo_, hist_hi_, 64);
    if (session_.auto_contrast) {
      // Percentiles of the context, kept inside the data's own range (a
      // coarse approximation can ring past it at sharp edges).
      session_.display.low = std::max(percentile(ctx->data, 0.5f), h.value_min);
      session_.display.high = std::min(percentile(ctx->data, 99.5f), h.value_max);
      if (session_.display.high <= session_.display.low) session_.display.high = session_.display.low + 1;
    }
  }
  // Difference of two close-ups of the same size.
  const int a = session_.diff_a, b = session_.diff_b;
  if (a >= 0 && b >= 0 && a < static_cast<int>(closeups_.size()) && b < static_cast<int>(closeups_.size()) && a != b) {
    const auto& A = closeups_[a]->image.source();
    const auto& B = closeups_[b]->image.source();
    if (A && B && A->width == B->width && (A.get() != diff_sources_[0] || B.get() != diff_sources_[1])) {
      auto diff = std::make_shared<ViewImage>(*A);
      diff_limit_ = 1e-6f;  // symmetric display limits: the largest |A - B|
      for (size_t i = 0; i < diff->data.size(); ++i) {
        diff->data[i] = A->data[i] - B->data[i];
        diff_limit_ = std::max(diff_limit_, std::fabs(diff->data[i]));
      }
      difference_ = diff;
      diff_sources_[0] = A.get();
      diff_sources_[1] = B.get();
    }
  } else {
    difference_.reset();
  }
  if (difference_) {
    DisplaySettings dd = session_.display;
    dd.low = -diff_limit_;
    dd.high = diff_limit_;
    dd.gamma = 1;
    difference_image_.update(difference_, dd, *pass_);
  }
}

// --- panels ---

void ViewerApp::draw_context_panel(float px, float py, float pw, float ph) {
  ImGui::SetNextWindowPos(ImVec2(px, py));
  ImGui::SetNextWindowSize(ImVec2(pw, ph));
  ImGui::Begin("Context", nullptr,
               ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove |
                   ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse | ImGuiWindowFlags_NoBringToFrontOnFocus |
                   ImGuiWindowFlags_NoBackground);  // the clear colour shows around the image
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  ImGui::InvisibleButton("canvas", avail, ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                                              ImGuiButtonFlags_MouseButtonMiddle);
  const int cw = context_width(), ch = context_height();
  if (!store_ || cw <= 0) {
    dl->AddText(ImVec2(p0.x + 20, p0.y + 20), IM_COL32(200, 200, 200, 255),
                building_.valid() ? status_.c_str() : "Drop a Lenswave store or an image here, or start with: lenswave-view STORE");
    ImGui::End();
    return;
  }
  const float fit = std::min(avail.x / cw, avail.y / ch);
  ctx_scale_ = fit * zoom_;
  const glm::vec2 panel_center(p0.x + avail.x / 2, p0.y + avail.y / 2);
  origin_ = panel_center - center_ * ctx_scale_;
  const auto to_screen = [&](float x, float y) {
    const glm::vec2 q = origin_ + glm::vec2(x, y) * ctx_scale_;
    return ImVec2(q.x, q.y);
  };
  dl->PushClipRect(p0, ImVec2(p0.x + avail.x, p0.y + avail.y), true);
  if (context_image_.ready())
    dl->AddImage(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(context_image_.texture())), to_screen(0, 0),
                 to_screen(static_cast<float>(context_image_.source()->width), static_cast<float>(context_image_.source()->height)));
  // Query windows, numbered in close-up order.
  for (size_t i = 0; i < session_.windows.size(); ++i) {
    const QueryWindow& w = session_.windows[i];
    const ImVec2 a = to_screen(static_cast<float>(w.x), static_cast<float>(w.y));
    const ImVec2 b = to_screen(static_cast<float>(w.x + kWindowSize), static_cast<float>(w.y + kWindowSize));
    dl->AddRect(a, b, color_of(static_cast<int>(i)), 0, 0, static_cast<int>(i) == selected_ ? 3.f : 1.5f);
    char label[32];
    std::snprintf(label, sizeof label, "%zu  r=%d", i + 1, std::min(w.levels_up, session_.context_level));
    dl->AddText(ImVec2(a.x + 2, a.y - 15), color_of(static_cast<int>(i)), label);
  }
  dl->PopClipRect();

  // Mouse: left adds / drags windows, right or middle drag pans, the wheel
  // moves through the slices (ctrl + wheel zooms).
  ImGuiIO& io = ImGui::GetIO();
  const glm::vec2 mouse = (glm::vec2(io.MousePos.x, io.MousePos.y) - origin_) / ctx_scale_;
  const float mx = mouse.x, my = mouse.y;
  if (ImGui::IsItemHovered()) {
    if (io.MouseWheel != 0) {
      if (io.KeyCtrl) {
        zoom_ = std::clamp(zoom_ * (io.MouseWheel > 0 ? 1.25f : 0.8f), 0.1f, 64.f);
        const float ns = fit * zoom_;
        // Keep the sample under the cursor in place.
        center_ = mouse - (glm::vec2(io.MousePos.x, io.MousePos.y) - panel_center) / ns;
      } else if (slices() > 1) {
        session_.slice = std::clamp(session_.slice + (io.MouseWheel > 0 ? -1 : 1), 0, slices() - 1);
      }
    }
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
      dragging_ = -1;
      for (int i = static_cast<int>(session_.windows.size()) - 1; i >= 0; --i) {
        const QueryWindow& w = session_.windows[i];
        if (mx >= w.x && mx < w.x + kWindowSize && my >= w.y && my < w.y + kWindowSize) {
          dragging_ = selected_ = i;
          drag_dx_ = mx - w.x;
          drag_dy_ = my - w.y;
          break;
        }
      }
      if (dragging_ < 0 && mx >= 0 && my >= 0 && mx < cw && my < ch && cw >= kWindowSize && ch >= kWindowSize) {
        QueryWindow w;
        w.x = static_cast<int>(mx) - kWindowSize / 2;
        w.y = static_cast<int>(my) - kWindowSize / 2;
        w.levels_up = std::min(2, session_.context_level);
        session_.windows.push_back(w);
        selected_ = dragging_ = static_cast<int>(session_.windows.size()) - 1;
        drag_dx_ = drag_dy_ = kWindowSize / 2.f;
        clamp_windows();
      }
    }
    // Readout: the context sample under the cursor, in level-0 coordinates.
    const int ix = static_cast<int>(std::floor(mx)), iy = static_cast<int>(std::floor(my));
    const auto& src = context_image_.source();
    if (src && ix >= 0 && iy >= 0 && ix < src->width && iy < src->height) {
      const float* v = src->at(ix, iy);
      char buf[160];
      const int s = 1 << session_.context_level;
      if (src->channels >= 3) std::snprintf(buf, sizeof buf, "x %d, y %d (level 0): %g %g %g", ix * s, iy * s, v[0], v[1], v[2]);
      else std::snprintf(buf, sizeof buf, "x %d, y %d (level 0): %g", ix * s, iy * s, v[0]);
      readout_ = buf;
    }
  }
  if (dragging_ >= 0 && ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    QueryWindow& w = session_.windows[dragging_];
    const int nx = static_cast<int>(std::lround(mx - drag_dx_)), ny = static_cast<int>(std::lround(my - drag_dy_));
    const int dx = nx - w.x, dy = ny - w.y;
    if (session_.linked)
      for (QueryWindow& o : session_.windows) {
        o.x += dx;
        o.y += dy;
      }
    else {
      w.x = nx;
      w.y = ny;
    }
    clamp_windows();
  } else {
    dragging_ = -1;
  }
  if (ImGui::IsItemActive() && (ImGui::IsMouseDragging(ImGuiMouseButton_Right) || ImGui::IsMouseDragging(ImGuiMouseButton_Middle))) {
    center_ -= glm::vec2(io.MouseDelta.x, io.MouseDelta.y) / ctx_scale_;
  }
  char info[160];
  std::snprintf(info, sizeof info, "slice %d/%d   context level %d (%dx%d)   %.1f ms/frame", session_.slice + 1, slices(),
                session_.context_level, cw, ch, frame_ms_);
  const ImVec2 at(p0.x + 6, p0.y + avail.y - 18), ts = ImGui::CalcTextSize(info);
  dl->AddRectFilled(ImVec2(at.x - 4, at.y - 2), ImVec2(at.x + ts.x + 4, at.y + ts.y + 2), IM_COL32(0, 0, 0, 170));
  dl->AddText(at, IM_COL32(230, 230, 230, 255), info);
  ImGui::End();
}

void ViewerApp::draw_closeups_panel(float px, float py, float pw, float ph) {
  ImGui::SetNextWindowPos(ImVec2(px, py));
  ImGui::SetNextWindowSize(ImVec2(pw, ph));
  ImGui::Begin("Close-ups", nullptr, ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse);
  const float avail = ImGui::GetContentRegionAvail().x;
  // One scale for all: the same on-screen size (every window covers the same
  // ground, 32 * 2^d level-0 pixels), or one screen pixel per sample.
  const int n = static_cast<int>(session_.windows.size());
  float side = 0;
  for (int i = 0; i < n; ++i) side = std::max(side, static_cast<float>(kWindowSize << request_of(session_.windows[i]).levels_up));
  const float cell = session_.one_to_one ? side : std::min(256.f, std::max(64.f, (avail - 8) / std::max(1, std::min(n, 2)) - 8));
  // Leader lines: over the context on the foreground, inside this panel
  // beneath the close-ups (channel 0), so no line ever covers a close-up.
  ImDrawList* fg = ImGui::GetForegroundDrawList();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->ChannelsSplit(2);
  dl->ChannelsSetCurrent(1);
  float x = 0;
  for (int i = 0; i < n; ++i) {
    CloseupSlot& c = *closeups_[i];
    const RoiRequest req = request_of(session_.windows[i]);
    const float size = session_.one_to_one ? static_cast<float>(kWindowSize << req.levels_up) : cell;
    if (i > 0 && x + size <= avail) ImGui::SameLine();
    else x = 0;
    x += size + 8;
    ImGui::BeginGroup();
    const ImVec2 p = ImGui::GetCursorScreenPos();
    if (c.image.ready())
      ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(c.image.texture())), ImVec2(size, size));
    else
      ImGui::Dummy(ImVec2(size, size));
    c.sx = p.x;
    c.sy = p.y;
    c.size = size;
    // The frame stays outside the samples (a 2 px stroke centred 1.5 px out).
    ImGui::GetWindowDrawList()->AddRect(ImVec2(p.x - 2, p.y - 2), ImVec2(p.x + size + 2, p.y + size + 2), color_of(i), 0, 0, 2);
    // Leader line from the query window to its close-up.
    const QueryWindow& w = session_.windows[i];
    const glm::vec2 f = origin_ + glm::vec2(w.x + kWindowSize, w.y + kWindowSize / 2.f) * ctx_scale_;
    const ImVec2 from(f.x, f.y);
    const ImVec2 to(p.x - 2, p.y + size / 2);
    const float t = to.x > from.x ? std::clamp((px - from.x) / (to.x - from.x), 0.f, 1.f) : 1.f;
    const ImVec2 edge(from.x + (to.x - from.x) * t, from.y + (to.y - from.y) * t);
    const ImU32 line = color_of(i) & IM_COL32(255, 255, 255, 150);
    fg->AddLine(from, edge, line, 1.5f);
    dl->ChannelsSetCurrent(0);
    dl->AddLine(edge, to, line, 1.5f);
    dl->ChannelsSetCurrent(1);
    if (ImGui::IsItemHovered() && c.image.source()) {
      const auto& s = c.image.source();
      const ImVec2 m = ImGui::GetIO().MousePos;
      const int sx = std::clamp(static_cast<int>((m.x - p.x) / size * s->width), 0, s->width - 1);
      const int sy = std::clamp(static_cast<int>((m.y - p.y) / size * s->height), 0, s->height - 1);
      const int step = 1 << (req.level - req.levels_up);
      char buf[160];
      const float* v = s->at(sx, sy);
      std::snprintf(buf, sizeof buf, "x %d, y %d (level 0): %g", ((w.x << req.levels_up) + sx) * step,
                    ((w.y << req.levels_up) + sy) * step, v[0]);
      readout_ = buf;
    }
    if (w.keep < 1)
      ImGui::Text("%d: r=%d, %dx%d, %.1f%% of coefficients", i + 1, req.levels_up, kWindowSize << req.levels_up,
                  kWindowSize << req.levels_up, 100 * w.keep);
    else
      ImGui::Text("%d: r=%d, %dx%d", i + 1, req.levels_up, kWindowSize << req.levels_up, kWindowSize << req.levels_up);
    ImGui::PushID(i);
    if (ImGui::SmallButton("export") && c.image.source()) {
      const auto& s = c.image.source();
      Image img;
      img.width = s->width;
      img.height = s->height;
      img.channel_names = s->channels >= 3 ? std::vector<std::string>{"R", "G", "B"} : std::vector<std::string>{"Y"};
      img.planes.resize(s->data.size());
      const size_t px = static_cast<size_t>(s->width) * s->height;
      for (int ch = 0; ch < s->channels; ++ch)
        for (size_t k = 0; k < px; ++k) img.planes[ch * px + k] = s->data[k * s->channels + ch];
      char name[96];
      std::snprintf(name, sizeof name, "closeup_%d_slice%d_d%d_r%d.exr", i + 1, session_.slice, req.level, req.levels_up);
      try {
        write_image(name, img, PixelType::kFloat);
        status_ = std::string("wrote ") + name;
      } catch (const std::exception& e) {
        error_ = e.what();
      }
    }
    ImGui::PopID();
    ImGui::EndGroup();
  }
  dl->ChannelsMerge();
  if (difference_ && difference_image_.ready()) {
    ImGui::Separator();
    ImGui::Text("difference %d - %d (limits +-max |difference|)", session_.diff_a + 1, session_.diff_b + 1);
    ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(difference_image_.texture())), ImVec2(cell, cell));
  }
  ImGui::End();
}

void ViewerApp::draw_controls_panel(float px, float py, float pw, float ph) {
  ImGui::SetNextWindowPos(ImVec2(px, py));
  ImGui::SetNextWindowSize(ImVec2(pw, ph));
  ImGui::Begin("Controls", nullptr, ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse);
  if (store_) {
    const PartHeader& h = store_->header(0);
    ImGui::TextWrapped("%s: %dx%d, %d slice(s), %s, %s, L=%d", session_.store.c_str(), h.original_width,
                       h.original_height, slices(), pixel_type_name(h.pixel_type), h.filter.c_str(), h.levels);
    int d = session_.context_level;
    if (ImGui::SliderInt("context level", &d, 0, levels())) set_context_level(d);
    if (slices() > 1) {
      int s = session_.slice + 1;
      if (ImGui::SliderInt("slice", &s, 1, slices())) session_.slice = s - 1;
      if (ImGui::Button(playing_ ? "Pause" : "Play")) playing_ = !playing_;
      ImGui::SameLine();
      ImGui::SetNextItemWidth(120);
      ImGui::SliderFloat("fps", &session_.fps, 0.5f, 30.f, "%.1f");
    }
    if (selected_ >= 0 && selected_ < static_cast<int>(session_.windows.size())) {
      QueryWindow& w = session_.windows[selected_];
      ImGui::SliderInt("window r", &w.levels_up, 0, session_.context_level);
      ImGui::SliderFloat("coefficients used", &w.keep, 0.001f, 1.f, "%.3f", ImGuiSliderFlags_Logarithmic);
      ImGui::SameLine();
      if (ImGui::Button("remove")) {
        session_.windows.erase(session_.windows.begin() + selected_);
        selected_ = -1;
        clamp_windows();
      }
    }
    ImGui::Checkbox("link windows", &session_.linked);
    ImGui::SameLine();
    ImGui::Checkbox("1:1 close-ups", &session_.one_to_one);
    const int n = static_cast<int>(session_.windows.size());
    ImGui::SetNextItemWidth(80);
    ImGui::InputInt("diff A", &session_.diff_a);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(80);
    ImGui::InputInt("B", &session_.diff_b);
    session_.diff_a = std::clamp(session_.diff_a, -1, n - 1);
    session_.diff_b = std::clamp(session_.diff_b, -1, n - 1);
    ImGui::Separator();
    DisplaySettings& ds = session_.display;
    ImGui::DragFloatRange2("limits", &ds.low, &ds.high, std::max(0.01f, (hist_hi_ - hist_lo_) / 500.f));
    if (ImGui::IsItemEdited()) session_.auto_contrast = false;
    ImGui::SameLine();
    if (ImGui::Checkbox("auto", &session_.auto_contrast)) contrast_source_.reset();
    ImGui::SliderFloat("gamma", &ds.gamma, 0.2f, 5.f, "%.2f", ImGuiSliderFlags_Logarithmic);
    if (ImGui::BeginCombo("colormap", ds.colormap.c_str())) {
      for (const std::string& c : colormap_names())
        if (ImGui::Selectable(c.c_str(), c == ds.colormap)) ds.colormap = c;
      ImGui::EndCombo();
    }
    if (!histogram_.empty())
      ImGui::PlotHistogram("##hist", histogram_.data(), static_cast<int>(histogram_.size()), 0, nullptr, 0.f, FLT_MAX,
                           ImVec2(pw - 20, 50));
    ImGui::TextUnformatted(readout_.c_str());
  }
  ImGui::Separator();
  if (ImGui::Button("Screenshot")) {
    char name[64];
    std::snprintf(name, sizeof name, "lenswave-view-%lld.png", static_cast<long long>(now_s()));
    screenshot_request_ = name;  // taken once this frame is drawn
  }
  ImGui::SameLine();
  ImGui::SetNextItemWidth(140);
  ImGui::InputText("##session", session_path_, sizeof session_path_);
  ImGui::SameLine();
  if (ImGui::Button("Save")) {
    try {
      save_session(session_, session_path_);
      status_ = std::string("saved ") + session_path_;
    } catch (const std::exception& e) {
      error_ = e.what();
    }
  }
  ImGui::SameLine();
  if (ImGui::Button("Load")) {
    try {
      Session s = load_session(session_path_);
      const std::string store = s.store;
      session_ = s;
      keep_display_ = true;
      if (!store.empty()) open(store);
      clamp_windows();
    } catch (const std::exception& e) {
      error_ = e.what();
    }
  }
  ImGui::SameLine();
  if (ImGui::Button("Help (F1)")) show_help_ = !show_help_;
  if (!status_.empty()) ImGui::TextWrapped("%s", status_.c_str());
  ImGui::End();
}

void ViewerApp::draw_help() {
  if (!show_help_) return;
  const ImVec2 ds = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(ds.x * 0.5f, ds.y * 0.5f), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::Begin("Shortcuts", &show_help_, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse);
  const char* lines[] = {
      "click on the image      add a 32x32 query window",  "drag a window           move it (all, when linked)",
      "Delete                  remove the selected window", "1 .. 9                  r of the selected window",
      "wheel / Up / Down       previous / next slice",      "PageUp / PageDown       10 slices back / on",
      "Space                   play / pause",               "[  ]                    context level down / up",
      "ctrl + wheel, + -       zoom;  right drag: pan",     "Home                    fit the image",
      "F12                     screenshot",                 "F1                      this help"};
  for (const char* l : lines) ImGui::TextUnformatted(l);
  ImGui::End();
}

// --- input ---

void ViewerApp::handle_keys() {
  std::vector<int> keys;
  keys.swap(pending_keys_);
  if (ImGui::GetIO().WantTextInput) return;
  for (const int key : keys) {
    if (key == GLFW_KEY_F1) show_help_ = !show_help_;
    if (!store_) continue;
    const int n = slices();
    switch (key) {
      case GLFW_KEY_UP: session_.slice = std::max(0, session_.slice - 1); break;
      case GLFW_KEY_DOWN: session_.slice = std::min(n - 1, session_.slice + 1); break;
      case GLFW_KEY_PAGE_UP: session_.slice = std::max(0, session_.slice - 10); break;
      case GLFW_KEY_PAGE_DOWN: session_.slice = std::min(n - 1, session_.slice + 10); break;
      case GLFW_KEY_SPACE: playing_ = !playing_; break;
      case GLFW_KEY_HOME:
        zoom_ = 1;
        center_ = glm::vec2(context_width(), context_height()) * 0.5f;
        break;
      case GLFW_KEY_LEFT_BRACKET: set_context_level(session_.context_level - 1); break;
      case GLFW_KEY_RIGHT_BRACKET: set_context_level(session_.context_level + 1); break;
      case GLFW_KEY_EQUAL:
      case GLFW_KEY_KP_ADD: zoom_ = std::min(64.f, zoom_ * 1.25f); break;
      case GLFW_KEY_MINUS:
      case GLFW_KEY_KP_SUBTRACT: zoom_ = std::max(0.1f, zoom_ * 0.8f); break;
      case GLFW_KEY_F12: screenshot_request_ = "lenswave-view.png"; break;
      case GLFW_KEY_DELETE:
        if (selected_ >= 0 && selected_ < static_cast<int>(session_.windows.size())) {
          session_.windows.erase(session_.windows.begin() + selected_);
          selected_ = -1;
          clamp_windows();
        }
        break;
      default:
        if (key >= GLFW_KEY_0 && key <= GLFW_KEY_9 && selected_ >= 0 &&
            selected_ < static_cast<int>(session_.windows.size()))
          session_.windows[selected_].levels_up = std::min(key - GLFW_KEY_0, session_.context_level);
    }
  }
}

// --- loops ---

void ViewerApp::draw_frame() {
  poll_async_build();
  if (!pending_drop_.empty()) {
    try {
      open(pending_drop_);
    } catch (const std::exception& e) {
      error_ = e.what();
    }
    pending_drop_.clear();
  }
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  handle_keys();
  if (playing_ && slices() > 1 && now_s() - last_step_ >= 1.0 / session_.fps) {
    session_.slice = (session_.slice + 1) % slices();
    last_step_ = now_s();
  }
  request_images();
  const ImVec2 size = ImGui::GetIO().DisplaySize;
  const float split = std::floor(size.x * 0.58f);
  draw_context_panel(0, 0, split, size.y);
  draw_closeups_panel(split, 0, size.x - split, std::floor(size.y * 0.62f));
  draw_controls_panel(split, std::floor(size.y * 0.62f), size.x - split, size.y - std::floor(size.y * 0.62f));
  draw_help();
  if (!error_.empty()) ImGui::OpenPopup("Error");
  if (ImGui::BeginPopupModal("Error", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::TextUnformatted(error_.c_str());
    if (ImGui::Button("OK")) {
      error_.clear();
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
  ImGui::Render();
}

void ViewerApp::render_and_swap() {
  int w, h;
  glfwGetFramebufferSize(window_, &w, &h);
  glViewport(0, 0, w, h);
  glClearColor(0.08f, 0.08f, 0.09f, 1.f);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

int ViewerApp::run() {
  while (!glfwWindowShouldClose(window_)) {
    const double t0 = now_s();
    // Idle (nothing playing, reconstructing or building): sleep until an
    // event or 50 ms, instead of redrawing flat out (no vsync under Xvfb).
    const bool busy = playing_ || building_.valid() || (service_ && !service_->idle()) || !pending_keys_.empty();
    if (busy) glfwPollEvents();
    else glfwWaitEventsTimeout(0.05);
    draw_frame();
    render_and_swap();
    if (!screenshot_request_.empty()) {
      try {
        save_screenshot(screenshot_request_);
        status_ = "wrote " + screenshot_request_;
      } catch (const std::exception& e) {
        error_ = e.what();
      }
      screenshot_request_.clear();
    }
    glfwSwapBuffers(window_);
    frame_ms_ = 0.9 * frame_ms_ + 0.1 * (now_s() - t0) * 1000.0;
  }
  return 0;
}

void ViewerApp::save_screenshot(const std::string& path) {
  int w, h;
  glfwGetFramebufferSize(window_, &w, &h);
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

int ViewerApp::screenshot(const std::string& path) {
  if (building_.valid()) {
    building_.wait();
    poll_async_build();
  }
  if (!store_) throw std::runtime_error(error_.empty() ? "nothing to show: give a store" : error_);
  glfwSwapInterval(0);
  // Frames until every image is in and the layout has settled.
  for (int i = 0; i < 6; ++i) {
    glfwPollEvents();
    draw_frame();
    render_and_swap();
    if (i < 5) glfwSwapBuffers(window_);
    if (service_) service_->wait_idle();
    if (building_.valid()) building_.wait();
  }
  if (!error_.empty()) throw std::runtime_error(error_);
  save_screenshot(path);
  return 0;
}

void ViewerApp::save_layout(const std::string& path) const {
  // Where each close-up is, and the state shown, for tests and scripts.
  nlohmann::json j;
  j["display"] = {{"low", session_.display.low}, {"high", session_.display.high}, {"gamma", session_.display.gamma},
                  {"colormap", session_.display.colormap}};
  j["slice"] = session_.slice;
  j["context_level"] = session_.context_level;
  j["closeups"] = nlohmann::json::array();
  for (size_t i = 0; i < closeups_.size(); ++i) {
    const RoiRequest r = request_of(session_.windows[i]);
    j["closeups"].push_back({{"x", closeups_[i]->sx}, {"y", closeups_[i]->sy}, {"size", closeups_[i]->size},
                             {"window", {r.x, r.y}}, {"levels_up", r.levels_up}, {"samples", kWindowSize << r.levels_up},
                             {"keep", session_.windows[i].keep}});
  }
  j["context_size"] = {context_width(), context_height()};
  std::ofstream(path) << j.dump(2) << "\n";
}

int ViewerApp::bench(int frames) {
  if (building_.valid()) {
    building_.wait();
    poll_async_build();
  }
  if (!store_) throw std::runtime_error(error_.empty() ? "nothing to show: give a store" : error_);
  glfwSwapInterval(0);
  const int d = session_.context_level;
  if (d < 3) set_context_level(std::min(3, levels()));
  if (session_.context_level < 3) throw std::runtime_error("--bench-frames needs a store with at least 3 levels");
  // Eight windows at r = 3 on a grid over the context.
  session_.windows.clear();
  const int cw = context_width(), ch = context_height();
  for (int i = 0; i < 8; ++i)
    session_.windows.push_back({(i % 4) * std::max(0, cw - kWindowSize) / 3, (i / 4) * std::max(0, ch - kWindowSize), 3});
  clamp_windows();
  // Two figures. Frame time: one UI frame per slice step, as when the
  // wheel turns once per frame; reconstruction runs on the workers and
  // close-ups fill in when ready (the UI never waits). Completion: from the
  // slice change until its context and all close-ups are on screen.
  const auto slice_ready = [&] {
    if (context_image_.source() != service_->context(session_.slice, session_.context_level)) return false;
    for (size_t i = 0; i < closeups_.size(); ++i)
      if (closeups_[i]->image.source() != service_->closeup(session_.slice, closeup_of(session_.windows[i]))) return false;
    return context_image_.source() != nullptr;
  };
  std::vector<double> ms, done_ms;
  for (int f = 0; f < frames + 2; ++f) {
    const double t0 = now_s();
    session_.slice = f % slices();
    glfwPollEvents();
    draw_frame();
    render_and_swap();
    glfwSwapBuffers(window_);
    glFinish();
    if (f >= 2) ms.push_back((now_s() - t0) * 1000.0);  // the first two warm up
  }
  for (int f = 0; f < std::min(frames, 20); ++f) {
    const double t0 = now_s();
    session_.slice = (f + frames) % slices();
    do {
      glfwPollEvents();
      draw_frame();
      render_and_swap();
      glfwSwapBuffers(window_);
    } while (!slice_ready());
    glFinish();
    done_ms.push_back((now_s() - t0) * 1000.0);
  }
  std::sort(done_ms.begin(), done_ms.end());
  std::sort(ms.begin(), ms.end());
  const double median = ms[ms.size() / 2], p95 = ms[std::min(ms.size() - 1, static_cast<size_t>(ms.size() * 0.95))];
  const PartHeader& h = store_->header(0);
  std::printf("median %.1f ms, p95 %.1f ms  (%d frames, %dx%d slices, context level %d, 8 windows at r=3)\n", median, p95,
              frames, h.original_width, h.original_height, session_.context_level);
  std::printf("slice complete (context and 8 close-ups on screen): median %.1f ms, p95 %.1f ms\n",
              done_ms[done_ms.size() / 2], done_ms[std::min(done_ms.size() - 1, static_cast<size_t>(done_ms.size() * 0.95))]);
  return 0;
}

}  // namespace lw::viewer
