// [SECTION] index
//   setup ..................... ViewerApp(), TempDir, open, show_store, builds
//   state ..................... extent, requests, set_level, request_images
//   panels .................... context, close-ups, controls, help, error
//   intents ................... key_intents, apply (the one place state changes)
//   interactive loop .......... draw_frame, after_frame, run
// The scripted modes (screenshot, bench, layout JSON) are in scripted_modes.cpp.
#include "viewer/viewer_app.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "store/store.h"
#include "common/georef.h"
#include "io/image_io.h"
#include "common/io_error.h"
#include "pipeline/store_build.h"
#include "pipeline/reconstruct.h"
#include "pipeline/transform_build.h"
#include "wavelet/parallel.h"

namespace lw::viewer {
namespace {

const ImU32 kColors[] = {IM_COL32(255, 80, 80, 255),  IM_COL32(80, 200, 255, 255), IM_COL32(120, 230, 90, 255),
                         IM_COL32(255, 200, 40, 255), IM_COL32(220, 110, 255, 255), IM_COL32(255, 140, 60, 255),
                         IM_COL32(60, 255, 200, 255), IM_COL32(255, 255, 255, 255)};
ImU32 color_of(int i) { return kColors[i % 8]; }

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
ImVec2 im(glm::vec2 v) { return ImVec2(v.x, v.y); }
glm::vec2 gv(ImVec2 v) { return glm::vec2(v.x, v.y); }

// SIGINT / SIGTERM end the loop like closing the window, so destructors run
// (and a temporary store is removed).
std::atomic<bool> quit_requested{false};
void on_signal(int) { quit_requested = true; }

void draw_scale_bar(ImDrawList* dl, const ScaleBar& b, ImVec2 at) {
  if (b.pixels <= 0) return;
  const ImVec2 ts = ImGui::CalcTextSize(b.label.c_str());
  dl->AddRectFilled(ImVec2(at.x - 4, at.y - ts.y - 6), ImVec2(at.x + std::max(b.pixels, ts.x) + 4, at.y + 6),
                    IM_COL32(0, 0, 0, 170));
  dl->AddLine(ImVec2(at.x, at.y), ImVec2(at.x + b.pixels, at.y), IM_COL32(255, 255, 255, 255), 3.f);
  dl->AddText(ImVec2(at.x, at.y - ts.y - 4), IM_COL32(255, 255, 255, 255), b.label.c_str());
}

// The same on one line (under a close-up): the bar, then its length.
void draw_scale_bar_inline(ImDrawList* dl, const ScaleBar& b, ImVec2 at, float height) {
  if (b.pixels <= 0) return;
  const ImVec2 ts = ImGui::CalcTextSize(b.label.c_str());
  const float y = at.y + height * 0.5f;
  dl->AddLine(ImVec2(at.x, y), ImVec2(at.x + b.pixels, y), IM_COL32(255, 255, 255, 255), 3.f);
  dl->AddText(ImVec2(at.x + b.pixels + 6, at.y + (height - ts.y) * 0.5f), IM_COL32(230, 230, 230, 255), b.label.c_str());
}

}  // namespace

// --- setup ---

TempDir::TempDir() {
  std::string pattern = (std::filesystem::temp_directory_path() / "lenswave-view-XXXXXX").string();
  if (!mkdtemp(pattern.data())) throw std::runtime_error(pattern + ": cannot create a temporary folder");
  path_ = pattern;
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

ViewerApp::ViewerApp(const ViewerOptions& o)
    : options_(o), platform_(o.width, o.height, !o.hidden) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  Session& s = state_.session;
  if (!o.session.empty()) {
    s = load_session(o.session);
    state_.keep_display = true;
  }
  if (o.slice >= 0) s.slice = o.slice;
  const std::string path = !o.store.empty() ? o.store : s.store;
  if (!path.empty()) {
    try {
      open(path);
    } catch (const std::exception& e) {
      state_.error = e.what();
    }
  }
  if (!o.colormap.empty()) {
    colormap_table(o.colormap);  // validates the name
    s.display.colormap = o.colormap;
  }
  if (o.one_to_one) s.one_to_one = true;
  if (o.linear) s.display.linear = true;
  if (!o.channels.empty()) s.display.channels = o.channels;
  if (store_) apply_start_options();
}

void ViewerApp::apply_start_options() {
  // Once, on the first store: a plain image opens only when it is built.
  if (start_options_applied_) return;
  start_options_applied_ = true;
  Session& s = state_.session;
  if (options_.context_level >= 0) set_level(options_.context_level);
  if (!options_.windows.empty()) s.windows = options_.windows;  // in samples of that level, not rescaled
  if (options_.slice >= 0) state_.part = part_of_slice(*store_->reader, options_.slice);  // "no slice S" names the store
  const int channels = static_cast<int>(store_->reader->header(0).channels.size());
  for (int c : options_.channels)
    if (c >= channels) {
      state_.error = s.store + ": --channels " + format_channels(options_.channels) + ": it has " + std::to_string(channels) +
                     " channel(s), 0-" + std::to_string(channels - 1);
      s.display.channels.clear();
    }
  clamp_windows(s.windows, extent());
  sync_closeups();
}

ViewerApp::~ViewerApp() {
  // GL objects before the platform (members go in reverse order: images_,
  // then store_, then platform_).
  building_ = {};
}

void ViewerApp::open(const std::string& path) {
  // A store opens as one; anything else (a plain image, a plain EXR image,
  // a folder of slices) is built on the fly.
  if (std::unique_ptr<StoreReader> store = lw::open_store_if_store(path)) {
    show_store(std::move(store), path, nullptr);
    return;
  }
  building_ = {};
  building_dir_ = std::make_unique<TempDir>();
  const std::string tmp = building_dir_->path() + "/" + std::filesystem::path(path).stem().string() + ".lws";
  state_.status = "building " + path + " ...";
  building_ = std::async(std::launch::async, [path, tmp] {
    StoreBuildOptions b;
    build_store(*open_slices({path}), tmp, b);
    Platform::wake();
    return tmp;
  });
}

void ViewerApp::poll_async_build() {
  if (!building_.valid() || building_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
  std::unique_ptr<TempDir> dir = std::move(building_dir_);
  try {
    const std::string built = building_.get();
    show_store(lw::open_store(built), built, std::move(dir));
    state_.status.clear();
  } catch (const std::exception& e) {
    state_.error = e.what();
    state_.status.clear();
  }
}

void ViewerApp::wait_for_build() {
  if (building_.valid()) {
    building_.wait();
    poll_async_build();
  }
}

void ViewerApp::show_store(std::unique_ptr<StoreReader> reader, const std::string& path, std::unique_ptr<TempDir> temp) {
  auto next = std::make_unique<OpenStore>();
  next->reader = std::move(reader);
  next->temp = std::move(temp);
  next->units = Units::of(next->reader->header(0).spacing, options_.unit);
  images_ = std::make_unique<GpuImages>();
  store_.reset();  // the old service stops before the new one starts
  // One core stays with the UI thread (and a software GL driver's threads):
  // on 2 cores, two workers made frames jitter between 7 and 18 ms.
  next->service = std::make_unique<ReconstructionService>(next->reader, std::max(1, hardware_threads() - 1),
                                                          [] { Platform::wake(); });
  store_ = std::move(next);
  Session& s = state_.session;
  s.store = path;
  const PartHeader& h = store_->reader->header(0);
  if (s.context_level < 0 || s.context_level > h.levels) s.context_level = std::min(h.levels, 2);
  // The session names a dataset slice; a range store may not start at 0.
  state_.part = 0;
  for (int p = 0; p < parts(); ++p)
    if (store_->reader->header(p).slice == s.slice) state_.part = p;
  // A loaded session keeps its display; otherwise start from the data range.
  if (h.value_max > h.value_min && !s.auto_contrast && !state_.keep_display) {
    s.display.low = h.value_min;
    s.display.high = h.value_max;
  }
  state_.keep_display = false;
  const ContextExtent c = extent();
  state_.view.fit(c.width, c.height);
  clamp_windows(s.windows, c);
  sync_closeups();
  if (!start_options_applied_) apply_start_options();
}

// --- state ---

int ViewerApp::levels() const { return store_ ? store_->reader->header(0).levels : 0; }
int ViewerApp::parts() const { return store_ ? store_->reader->parts() : 0; }
int ViewerApp::dataset_slice(int part) const { return store_ ? store_->reader->header(part).slice : part; }

ContextExtent ViewerApp::extent() const {
  if (!store_) return {};
  const PartHeader& h = store_->reader->header(0);
  const int d = state_.session.context_level;
  const LevelExtent e = original_extent(h, d);
  return {e.width, e.height, d};
}

RoiRequest ViewerApp::request_of(const QueryWindow& w) const {
  const int d = state_.session.context_level;
  return {d, w.x, w.y, kWindowSize, kWindowSize, std::min(w.levels_up, d)};
}

DisplaySettings ViewerApp::display_of(const QueryWindow& w) const {
  DisplaySettings d = state_.session.display;
  if (w.own_limits) {
    d.low = w.low;
    d.high = w.high;
  }
  return d;
}

void ViewerApp::set_level(int d) {
  Session& s = state_.session;
  d = std::clamp(d, 0, levels());
  if (d == s.context_level) return;
  rescale_windows(s.windows, s.context_level, d);
  state_.view.change_level(s.context_level, d);
  s.context_level = d;
  images_->contrast_source.reset();
  clamp_windows(s.windows, extent());
}

void ViewerApp::sync_closeups() {
  auto& c = images_->closeups;
  while (c.size() < state_.session.windows.size()) c.push_back(std::make_unique<CloseupImages>());
  c.resize(state_.session.windows.size());
}

namespace {

// a - b into `out` (same size), and the largest |a - b| (at least 1e-6).
float difference_of(const ViewImage& a, const ViewImage& b, ViewImage& out) {
  out = a;
  float limit = 1e-6f;
  for (size_t k = 0; k < out.data.size(); ++k) {
    out.data[k] = a.data[k] - b.data[k];
    limit = std::max(limit, std::fabs(out.data[k]));
  }
  return limit;
}

// Differences show with symmetric limits, +-max |difference|, no gamma.
DisplaySettings difference_display(DisplaySettings d, float limit) {
  d.low = -limit;
  d.high = limit;
  d.gamma = 1;
  return d;
}

}  // namespace

void DifferenceImage::update(const std::shared_ptr<const ViewImage>& a, const std::shared_ptr<const ViewImage>& b,
                             const DisplaySettings& shown) {
  if (a && b && a->data.size() == b->data.size() && (a != a_ || b != b_)) {
    auto diff = std::make_shared<ViewImage>();
    limit_ = difference_of(*a, *b, *diff);
    image.update(diff, difference_display(shown, limit_));
    a_ = a;
    b_ = b;
  }
  image.update(nullptr, difference_display(shown, limit_));
}

void ViewerApp::request_images() {
  if (!store_) return;
  ReconstructionService& service = *store_->service;
  Session& s = state_.session;
  const int p = state_.part, d = s.context_level;
  s.slice = dataset_slice(p);
  service.focus(p, 2);
  sync_closeups();
  // Auto contrast and histogram follow the context image; the limits are
  // settled before anything is mapped for display.
  const std::shared_ptr<const ViewImage> context = service.context(p, d);
  const auto& ctx = context ? context : images_->context.source();
  if (ctx && ctx != images_->contrast_source) {
    images_->contrast_source = ctx;
    const PartHeader& h = store_->reader->header(p);
    images_->hist_lo = h.value_min;
    images_->hist_hi = h.value_max > h.value_min ? h.value_max : h.value_min + 1;
    images_->histogram = histogram(ctx->data, images_->hist_lo, images_->hist_hi, 64);
    if (s.auto_contrast) {
      // Percentiles of the context, kept inside the data's own range (a
      // coarse approximation can ring past it at sharp edges).
      s.display.low = std::max(percentile(ctx->data, 0.5f), h.value_min);
      s.display.high = std::min(percentile(ctx->data, 99.5f), h.value_max);
      if (s.display.high <= s.display.low) s.display.high = s.display.low + 1;
    }
  }
  images_->context.update(context, s.display);
  std::vector<CloseupRequest> reqs;
  if (extent().holds_a_window())
    for (size_t i = 0; i < s.windows.size(); ++i) {
      const QueryWindow& w = s.windows[i];
      CloseupImages& c = *images_->closeups[i];
      const DisplaySettings shown = display_of(w);
      reqs.push_back(closeup_of(w));
      c.image.update(service.closeup(p, reqs.back()), shown);
      if (w.pinned < 0) continue;
      // The same window on the pinned slice, and current minus pinned.
      for (int q = 0; q < parts(); ++q)
        if (dataset_slice(q) == w.pinned) c.pinned.update(service.closeup(q, reqs.back()), shown);
      c.difference.update(c.image.source(), c.pinned.source(), shown);
    }
  // Difference of two close-ups of the same size.
  const int a = s.diff_a, b = s.diff_b, n = static_cast<int>(images_->closeups.size());
  if (a >= 0 && b >= 0 && a < n && b < n && a != b)
    images_->ab_difference.update(images_->closeups[a]->image.source(), images_->closeups[b]->image.source(), s.display);
  // Neighbouring slices next, so scrubbing finds them ready.
  for (int ds : {1, -1, 2}) {
    const int next = p + ds;
    if (next >= 0 && next < parts()) service.prefetch(next, d, reqs);
  }
  const std::string err = service.take_error();
  if (!err.empty()) state_.error = err;
}

// --- panels ---

void ViewerApp::note_panel(const char* name, bool fill) {
  const ImVec2 p = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
  panels_.push_back({name, Rect{p.x, p.y, size.x, size.y}});
  // Its background, drawn by Platform::render as a clear (see there).
  // ImGui leaves out a window's border with its background: drawn here as
  // ImGui draws it (outside the content's clip rectangle).
  if (!fill) return;
  fills_.push_back({p.x, p.y, size.x, size.y, ImGui::GetColorU32(ImGuiCol_WindowBg)});
  const ImGuiStyle& style = ImGui::GetStyle();
  if (style.WindowBorderSize <= 0) return;
  const ImVec2 q(p.x + size.x, p.y + size.y);
  ImGui::PushClipRect(p, q, false);
  ImGui::GetWindowDrawList()->AddRect(p, q, ImGui::GetColorU32(ImGuiCol_Border), style.WindowRounding, 0, style.WindowBorderSize);
  ImGui::PopClipRect();
}

std::vector<Intent> ViewerApp::draw_context_panel(const Rect& r) {
  std::vector<Intent> out;
  const Session& s = state_.session;
  ImGui::SetNextWindowPos(ImVec2(r.x, r.y));
  ImGui::SetNextWindowSize(ImVec2(r.width, r.height));
  ImGui::Begin("Context", nullptr,
               ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove |
                   ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse |
                   ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_NoBackground);  // the clear colour shows around
  note_panel("Context");
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  ImGui::InvisibleButton("canvas", avail, ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                                              ImGuiButtonFlags_MouseButtonMiddle);
  const ContextExtent c = extent();
  if (!store_ || c.width <= 0) {
    dl->AddText(ImVec2(p0.x + 20, p0.y + 20), IM_COL32(200, 200, 200, 255),
                building_.valid() ? state_.status.c_str()
                                  : "Drop a Lenswave store or an image here, or start with: lenswave-view STORE");
    ImGui::End();
    return out;
  }
  ViewMapping& view = state_.view;
  view.set_frame(gv(p0), gv(avail), c.width, c.height);
  dl->PushClipRect(p0, ImVec2(p0.x + avail.x, p0.y + avail.y), true);
  if (images_->context.ready()) {
    const auto& src = images_->context.source();
    images_->pass.draw(dl, images_->context, im(view.to_screen({0, 0})),
                                    im(view.to_screen({static_cast<float>(src->width), static_cast<float>(src->height)})));
  }
  // Query windows, numbered in close-up order.
  for (size_t i = 0; i < s.windows.size(); ++i) {
    const QueryWindow& w = s.windows[i];
    const ImVec2 a = im(view.to_screen({w.x, w.y}));
    const ImVec2 b = im(view.to_screen({w.x + kWindowSize, w.y + kWindowSize}));
    dl->AddRect(a, b, color_of(static_cast<int>(i)), 0, 0, static_cast<int>(i) == state_.selected ? 3.f : 1.5f);
    char label[48];
    std::snprintf(label, sizeof label, "%zu  r=%d%s", i + 1, std::min(w.levels_up, s.context_level),
                  w.pinned >= 0 ? "  pinned" : "");
    dl->AddText(ImVec2(a.x + 2, a.y - 15), color_of(static_cast<int>(i)), label);
  }
  dl->PopClipRect();

  // Mouse: left adds / drags windows, right or middle drag pans, the wheel
  // moves through the slices (ctrl + wheel zooms).
  ImGuiIO& io = ImGui::GetIO();
  const glm::vec2 mouse = view.to_sample(gv(io.MousePos));
  if (ImGui::IsItemHovered()) {
    if (io.MouseWheel != 0) {
      if (io.KeyCtrl) out.push_back(intent::ZoomAt{gv(io.MousePos), io.MouseWheel > 0 ? 1.25f : 0.8f});
      else out.push_back(intent::StepPart{io.MouseWheel > 0 ? -1 : 1});
    }
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
      const int hit = window_at(s.windows, mouse);
      if (hit >= 0) out.push_back(intent::Press{hit, mouse});
      else out.push_back(intent::AddWindow{mouse});
    }
    // Readout: the context sample under the cursor, at level-0 coordinates.
    const int ix = static_cast<int>(std::floor(mouse.x)), iy = static_cast<int>(std::floor(mouse.y));
    const auto& src = images_->context.source();
    if (src && ix >= 0 && iy >= 0 && ix < src->width && iy < src->height) {
      state_.readout = readout_of(*src, ix, iy, s.context_level, ix, iy);
    }
  }
  if (state_.dragging >= 0) {
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) out.push_back(intent::DragTo{mouse});
    else out.push_back(intent::Release{});
  }
  if (ImGui::IsItemActive() && (ImGui::IsMouseDragging(ImGuiMouseButton_Right) || ImGui::IsMouseDragging(ImGuiMouseButton_Middle)))
    out.push_back(intent::Pan{gv(io.MouseDelta)});
  draw_scale_bar(dl, scale_bar(store_->units, s.context_level, view.scale(), 150), ImVec2(p0.x + 14, p0.y + avail.y - 34));
  char info[160];
  std::snprintf(info, sizeof info, "slice %d/%d   context level %d (%dx%d)   %.1f ms/frame", state_.part + 1, parts(),
                s.context_level, c.width, c.height, state_.frame_ms);
  const ImVec2 at(p0.x + 6, p0.y + avail.y - 18), ts = ImGui::CalcTextSize(info);
  dl->AddRectFilled(ImVec2(at.x - 4, at.y - 2), ImVec2(at.x + ts.x + 4, at.y + ts.y + 2), IM_COL32(0, 0, 0, 170));
  dl->AddText(at, IM_COL32(230, 230, 230, 255), info);
  ImGui::End();
  return out;
}

std::vector<Intent> ViewerApp::draw_closeups_panel(const Rect& r) {
  std::vector<Intent> out;
  const Session& s = state_.session;
  ImGui::SetNextWindowPos(ImVec2(r.x, r.y));
  ImGui::SetNextWindowSize(ImVec2(r.width, r.height));
  ImGui::Begin("Close-ups", nullptr, ImGuiWindowFlags_NoBackground | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse);
  note_panel("Close-ups", true);
  const int n = static_cast<int>(s.windows.size());
  // Cells in order: each window, then its pinned slice and the difference,
  // then the swipe of two close-ups. One on-screen size for all (every
  // window covers the same ground, 32 * 2^d level-0 pixels), chosen so that
  // every cell fits (layout.h), or one screen pixel per sample (the panel
  // scrolls when they do not fit).
  struct Cell {
    int window;
    int kind;  // 0 close-up, 1 pinned, 2 difference with the pinned slice, 3 swipe, 4 difference A - B
  };
  std::vector<Cell> cells;
  for (int i = 0; i < n; ++i) {
    cells.push_back({i, 0});
    if (s.windows[i].pinned >= 0) {
      cells.push_back({i, 1});
      cells.push_back({i, 2});
    }
  }
  const bool swipe = s.swipe_a >= 0 && s.swipe_b >= 0 && s.swipe_a < n && s.swipe_b < n && s.swipe_a != s.swipe_b &&
                     request_of(s.windows[s.swipe_a]).levels_up == request_of(s.windows[s.swipe_b]).levels_up;
  if (swipe) cells.push_back({s.swipe_a, 3});
  const bool ab = s.diff_a >= 0 && s.diff_b >= 0 && s.diff_a < n && s.diff_b < n && s.diff_a != s.diff_b &&
                  images_->ab_difference.image.ready() &&
                  images_->ab_difference.first() == images_->closeups[s.diff_a]->image.source();
  if (ab) cells.push_back({s.diff_a, 4});
  const ImGuiStyle& style = ImGui::GetStyle();
  const float label_h = 2 * ImGui::GetFrameHeightWithSpacing();  // a label line, a scale-bar line
  const float gap = 8 + style.ItemSpacing.x;
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const CloseupGrid grid = closeup_grid(static_cast<int>(cells.size()), avail.x, avail.y, label_h, gap);
  // Leader lines: over the context on the foreground, inside this panel
  // beneath the close-ups (channel 0), so no line ever covers a close-up.
  ImDrawList* fg = ImGui::GetForegroundDrawList();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->ChannelsSplit(2);
  dl->ChannelsSetCurrent(1);
  float x = 0;
  for (size_t k = 0; k < cells.size(); ++k) {
    const Cell cell = cells[k];
    const QueryWindow& w = s.windows[cell.window];
    CloseupImages& c = *images_->closeups[cell.window];
    const RoiRequest req = request_of(w);
    const float size = s.one_to_one ? static_cast<float>(kWindowSize << req.levels_up) : grid.cell;
    if (k > 0 && (s.one_to_one ? x + size + gap <= avail.x : k % grid.columns != 0)) ImGui::SameLine(0, gap);
    else x = 0;
    x += size + gap;
    ImGui::BeginGroup();
    ImGui::PushID(static_cast<int>(k));
    const ImVec2 p = ImGui::GetCursorScreenPos();
    ImGui::Dummy(ImVec2(size, size));
    const bool hovered = ImGui::IsItemHovered();
    const ImVec2 q(p.x + size, p.y + size);
    const GlImage* shown = &c.image;
    if (cell.kind == 0) {
      images_->pass.draw(dl, c.image, p, q);
      c.drawn = {p.x, p.y, size, size};
    } else if (cell.kind == 1) {
      images_->pass.draw(dl, c.pinned, p, q);
      shown = &c.pinned;
    } else if (cell.kind == 2) {
      images_->pass.draw(dl, c.difference.image, p, q);
      shown = &c.difference.image;
    } else if (cell.kind == 4) {
      images_->pass.draw(dl, images_->ab_difference.image, p, q);
      shown = &images_->ab_difference.image;
    } else {
      // Swipe: A left of the divider, B right of it.
      const float t = std::clamp(s.swipe_at, 0.f, 1.f), xs = p.x + size * t;
      images_->pass.draw(dl, c.image, p, ImVec2(xs, q.y), ImVec2(0, 0), ImVec2(t, 1));
      images_->pass.draw(dl, images_->closeups[s.swipe_b]->image, ImVec2(xs, p.y), q, ImVec2(t, 0), ImVec2(1, 1));
      dl->AddLine(ImVec2(xs, p.y), ImVec2(xs, q.y), IM_COL32(255, 255, 255, 220), 2);
      if (hovered && ImGui::IsMouseDown(ImGuiMouseButton_Left))
        state_.session.swipe_at = std::clamp((ImGui::GetIO().MousePos.x - p.x) / size, 0.f, 1.f);
    }
    // The frame stays outside the samples (a 2 px stroke centred 1.5 px out).
    const ImU32 frame = cell.kind >= 3 ? IM_COL32(255, 255, 255, 255) : color_of(cell.window);
    dl->AddRect(ImVec2(p.x - 2, p.y - 2), ImVec2(q.x + 2, q.y + 2), frame, 0, 0, 2);
    if (cell.kind == 0) {
      // Leader line from the query window to its close-up.
      const glm::vec2 f = state_.view.to_screen({w.x + kWindowSize, w.y + kWindowSize / 2.f});
      const ImVec2 to(p.x - 2, p.y + size / 2);
      const float t = to.x > f.x ? std::clamp((r.x - f.x) / (to.x - f.x), 0.f, 1.f) : 1.f;
      const ImVec2 edge(f.x + (to.x - f.x) * t, f.y + (to.y - f.y) * t);
      const ImU32 line = color_of(cell.window) & IM_COL32(255, 255, 255, 150);
      fg->AddLine(im(f), edge, line, 1.5f);
      dl->ChannelsSetCurrent(0);
      dl->AddLine(edge, to, line, 1.5f);
      dl->ChannelsSetCurrent(1);
    }
    if (hovered && shown->source() && cell.kind != 3) {
      const auto& src = shown->source();
      const ImVec2 m = ImGui::GetIO().MousePos;
      const int sx = std::clamp(static_cast<int>((m.x - p.x) / size * src->width), 0, src->width - 1);
      const int sy = std::clamp(static_cast<int>((m.y - p.y) / size * src->height), 0, src->height - 1);
      state_.readout = readout_of(*src, sx, sy, req.level - req.levels_up, (w.x << req.levels_up) + sx, (w.y << req.levels_up) + sy);
    }
    if (cell.kind == 0) {
      // Short labels in small cells, so a cell's group is never wider than its image.
      const bool wide = size >= 170;
      if (w.keep < 1 && wide) ImGui::Text("%d: r=%d, %.1f%%", cell.window + 1, req.levels_up, 100 * w.keep);
      else if (w.keep < 1) ImGui::Text("%d: %.1f%%", cell.window + 1, 100 * w.keep);
      else if (wide) ImGui::Text("%d: r=%d, %d^2", cell.window + 1, req.levels_up, kWindowSize << req.levels_up);
      else ImGui::Text("%d: r=%d", cell.window + 1, req.levels_up);
      ImGui::SameLine();
      if (ImGui::SmallButton(wide ? "export" : "exr")) out.push_back(intent::ExportCloseup{cell.window});
    } else if (cell.kind == 1) {
      ImGui::Text("%d: slice %d", cell.window + 1, w.pinned + 1);
    } else if (cell.kind == 2) {
      ImGui::Text("%d: this - slice %d", cell.window + 1, w.pinned + 1);
    } else if (cell.kind == 3) {
      ImGui::Text("swipe %d | %d", s.swipe_a + 1, s.swipe_b + 1);
    } else {
      ImGui::Text("%d - %d", s.diff_a + 1, s.diff_b + 1);
    }
    // The scale bar on its own line under the image, never over its samples.
    const ImVec2 bar_at = ImGui::GetCursorScreenPos();
    ImGui::Dummy(ImVec2(size, ImGui::GetFrameHeight()));
    draw_scale_bar_inline(dl, scale_bar(store_->units, req.level - req.levels_up, size / (kWindowSize << req.levels_up), size * 0.5f),
                          bar_at, ImGui::GetFrameHeight());
    ImGui::PopID();
    ImGui::EndGroup();
  }
  dl->ChannelsMerge();
  ImGui::End();
  return out;
}

std::vector<Intent> ViewerApp::draw_controls_panel(const Rect& r) {
  std::vector<Intent> out;
  Session& s = state_.session;
  ImGui::SetNextWindowPos(ImVec2(r.x, r.y));
  ImGui::SetNextWindowSize(ImVec2(r.width, r.height));
  ImGui::Begin("Controls", nullptr, ImGuiWindowFlags_NoBackground | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse);
  note_panel("Controls", true);
  if (store_) {
    const PartHeader& h = store_->reader->header(0);
    ImGui::TextWrapped("%s: %dx%d, %d slice(s), %s, %s, L=%d", s.store.c_str(), h.original_width, h.original_height,
                       parts(), pixel_type_name(h.pixel_type), h.filter.c_str(), h.levels);
    int d = s.context_level;
    if (ImGui::SliderInt("context level", &d, 0, levels())) out.push_back(intent::SetLevel{d});
    if (parts() > 1) {
      int p = state_.part + 1;
      if (ImGui::SliderInt("slice", &p, 1, parts(), dataset_slice(state_.part) != state_.part ? "part %d" : "%d"))
        out.push_back(intent::SetPart{p - 1});
      if (ImGui::Button(state_.playing ? "Pause" : "Play")) out.push_back(intent::TogglePlay{});
      ImGui::SameLine();
      ImGui::SetNextItemWidth(120);
      ImGui::SliderFloat("fps", &s.fps, 0.5f, 30.f, "%.1f");
    }
    const int n = static_cast<int>(s.windows.size());
    if (state_.selected >= 0 && state_.selected < n) {
      const int i = state_.selected;
      QueryWindow& w = s.windows[i];
      ImGui::Text("window %d", i + 1);
      int rr = w.levels_up;
      if (ImGui::SliderInt("window r", &rr, 0, s.context_level)) out.push_back(intent::SetR{i, rr});
      ImGui::SliderFloat("coefficients used", &w.keep, 0.001f, 1.f, "%.3f", ImGuiSliderFlags_Logarithmic);
      if (ImGui::Button("remove")) out.push_back(intent::RemoveWindow{i});
      if (parts() > 1) {
        ImGui::SameLine();
        if (w.pinned < 0) {
          if (ImGui::Button("pin this slice")) out.push_back(intent::Pin{i, dataset_slice(state_.part)});
        } else if (ImGui::Button("unpin")) {
          out.push_back(intent::Pin{i, -1});
        }
      }
      ImGui::SameLine();
      if (ImGui::Checkbox("own limits", &w.own_limits) && w.own_limits) {
        w.low = s.display.low;
        w.high = s.display.high;
      }
      if (w.own_limits)
        ImGui::DragFloatRange2("window limits", &w.low, &w.high, std::max(0.01f, (images_->hist_hi - images_->hist_lo) / 500.f));
    }
    ImGui::Checkbox("link windows", &s.linked);
    ImGui::SameLine();
    ImGui::Checkbox("1:1 close-ups", &s.one_to_one);
    ImGui::SameLine();
    ImGui::Checkbox("linear", &s.display.linear);
    // Two close-up numbers (-1: none) on one row.
    const auto pair_row = [n](const char* a_label, const char* b_label, int* a, int* b) {
      ImGui::SetNextItemWidth(80);
      ImGui::InputInt(a_label, a);
      ImGui::SameLine();
      ImGui::SetNextItemWidth(80);
      ImGui::InputInt(b_label, b);
      *a = std::clamp(*a, -1, n - 1);
      *b = std::clamp(*b, -1, n - 1);
    };
    pair_row("diff A", "B##diff", &s.diff_a, &s.diff_b);
    pair_row("swipe A", "B##swipe", &s.swipe_a, &s.swipe_b);
    ImGui::Separator();
    DisplaySettings& ds = s.display;
    ImGui::DragFloatRange2("limits", &ds.low, &ds.high, std::max(0.01f, (images_->hist_hi - images_->hist_lo) / 500.f));
    if (ImGui::IsItemEdited()) s.auto_contrast = false;
    ImGui::SameLine();
    if (ImGui::Checkbox("auto", &s.auto_contrast)) out.push_back(intent::AutoContrast{});
    ImGui::SliderFloat("gamma", &ds.gamma, 0.2f, 5.f, "%.2f", ImGuiSliderFlags_Logarithmic);
    if (ImGui::BeginCombo("colormap", ds.colormap.c_str())) {
      for (const std::string& c : colormap_names())
        if (ImGui::Selectable(c.c_str(), c == ds.colormap)) ds.colormap = c;
      ImGui::EndCombo();
    }
    draw_channel_pick(ds);
    if (!images_->histogram.empty())
      ImGui::PlotHistogram("##hist", images_->histogram.data(), static_cast<int>(images_->histogram.size()), 0, nullptr, 0.f,
                           FLT_MAX, ImVec2(r.width - 20, 50));
    ImGui::TextUnformatted(state_.readout.c_str());
  }
  ImGui::Separator();
  if (ImGui::Button("Screenshot")) {
    char name[64];
    std::snprintf(name, sizeof name, "lenswave-view-%lld.png", static_cast<long long>(std::time(nullptr)));
    out.push_back(intent::Screenshot{name});
  }
  ImGui::SameLine();
  ImGui::SetNextItemWidth(140);
  ImGui::InputText("##session", state_.session_path, sizeof state_.session_path);
  ImGui::SameLine();
  if (ImGui::Button("Save")) out.push_back(intent::SaveSession{state_.session_path});
  ImGui::SameLine();
  if (ImGui::Button("Load")) out.push_back(intent::LoadSession{state_.session_path});
  ImGui::SameLine();
  if (ImGui::Button("Help (F1)")) out.push_back(intent::ToggleHelp{});
  if (!state_.status.empty()) ImGui::TextWrapped("%s", state_.status.c_str());
  ImGui::End();
  return out;
}

std::string ViewerApp::readout_of(const ViewImage& src, int sx, int sy, int level, int lx, int ly) const {
  // Where (level-0 coordinates, in the store's units), every channel's
  // value, and the map coordinates of the sample's centre when the store is
  // georeferenced.
  const int k = 1 << level;
  const Units& u = store_->units;
  std::string text = format_length(static_cast<float>(lx) * k * u.x, u) + ", " + format_length(static_cast<float>(ly) * k * u.y, u) + ":";
  char num[96];
  const float* v = src.at(sx, sy);
  for (int ch = 0; ch < src.channels; ++ch) {
    std::snprintf(num, sizeof num, " %g", v[ch]);
    text += num;
  }
  const PartHeader& h = store_->reader->header(state_.part);
  if (h.geo.valid) {
    const auto m = map_coordinates(h.geo, level_sampling(h, level), lx + 0.5, ly + 0.5);
    std::snprintf(num, sizeof num, "\nmap %.3f, %.3f", m[0], m[1]);
    text += num;
    const std::string crs = crs_name(h.geo);
    if (!crs.empty()) text += "  " + crs;
  }
  return text;
}

void ViewerApp::draw_channel_pick(DisplaySettings& ds) {
  // One channel (through the colormap) or three as R, G, B, of any number.
  if (!store_) return;
  const std::vector<std::string>& names = store_->reader->header(state_.part).channels;
  const int n = static_cast<int>(names.size());
  if (n < 2) return;
  std::vector<int> shown = shown_channels(ds, n);
  bool rgb = shown.size() == 3;
  if (n >= 3 && ImGui::Checkbox("RGB of channels", &rgb)) {
    shown = rgb ? std::vector<int>{0, 1, 2} : std::vector<int>{shown[0]};
    ds.channels = shown;
  }
  static const char* kLabels[3] = {"R", "G", "B"};
  for (size_t i = 0; i < shown.size(); ++i) {
    if (i > 0) ImGui::SameLine();
    ImGui::SetNextItemWidth(rgb ? 100.f : 150.f);
    const std::string label = std::string(rgb ? kLabels[i] : "channel") + "##pick" + std::to_string(i);
    if (ImGui::BeginCombo(label.c_str(), names[shown[i]].c_str())) {
      for (int c = 0; c < n; ++c)
        if (ImGui::Selectable((names[c] + "##" + std::to_string(c)).c_str(), c == shown[i])) {
          shown[i] = c;
          ds.channels = shown;
        }
      ImGui::EndCombo();
    }
  }
}

void ViewerApp::draw_help() {
  if (!state_.show_help) return;
  const ImVec2 ds = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(ds.x * 0.5f, ds.y * 0.5f), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::Begin("Shortcuts", &state_.show_help, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse);
  note_panel("Shortcuts");
  const char* lines[] = {
      "click on the image      add a 32x32 query window",  "drag a window           move it (all, when linked)",
      "Delete                  remove the selected window", "1 .. 9                  r of the selected window",
      "wheel / Up / Down       previous / next slice",      "PageUp / PageDown       10 slices back / on",
      "Space                   play / pause",               "[  ]                    context level down / up",
      "ctrl + wheel, + -       zoom;  right drag: pan",     "Home                    fit the image",
      "L                       nearest / linear display",   "F12                     screenshot",
      "F1                      this help"};
  for (const char* l : lines) ImGui::TextUnformatted(l);
  ImGui::End();
}

void ViewerApp::draw_error() {
  if (!state_.error.empty()) ImGui::OpenPopup("Error");
  if (ImGui::BeginPopupModal("Error", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    note_panel("Error");
    ImGui::TextUnformatted(state_.error.c_str());
    if (ImGui::Button("OK")) {
      state_.error.clear();
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
}

// --- intents ---

std::vector<Intent> ViewerApp::key_intents(const std::vector<int>& keys) {
  std::vector<Intent> out;
  if (ImGui::GetIO().WantTextInput) return out;
  for (const int key : keys) {
    switch (key) {
      case GLFW_KEY_F1: out.push_back(intent::ToggleHelp{}); break;
      case GLFW_KEY_UP: out.push_back(intent::StepPart{-1}); break;
      case GLFW_KEY_DOWN: out.push_back(intent::StepPart{1}); break;
      case GLFW_KEY_PAGE_UP: out.push_back(intent::StepPart{-10}); break;
      case GLFW_KEY_PAGE_DOWN: out.push_back(intent::StepPart{10}); break;
      case GLFW_KEY_SPACE: out.push_back(intent::TogglePlay{}); break;
      case GLFW_KEY_HOME: out.push_back(intent::Fit{}); break;
      case GLFW_KEY_LEFT_BRACKET: out.push_back(intent::SetLevel{state_.session.context_level - 1}); break;
      case GLFW_KEY_RIGHT_BRACKET: out.push_back(intent::SetLevel{state_.session.context_level + 1}); break;
      case GLFW_KEY_EQUAL:
      case GLFW_KEY_KP_ADD: out.push_back(intent::ZoomAt{{-1, -1}, 1.25f}); break;
      case GLFW_KEY_MINUS:
      case GLFW_KEY_KP_SUBTRACT: out.push_back(intent::ZoomAt{{-1, -1}, 0.8f}); break;
      case GLFW_KEY_L: state_.session.display.linear = !state_.session.display.linear; break;
      case GLFW_KEY_F12: out.push_back(intent::Screenshot{"lenswave-view.png"}); break;
      case GLFW_KEY_DELETE: out.push_back(intent::RemoveWindow{state_.selected}); break;
      default:
        if (key >= GLFW_KEY_0 && key <= GLFW_KEY_9) out.push_back(intent::SetR{state_.selected, key - GLFW_KEY_0});
    }
  }
  return out;
}

void ViewerApp::apply(const Intent& any) {
  Session& s = state_.session;
  const int n = parts();
  std::visit(
      [&](const auto& i) {
        using T = std::decay_t<decltype(i)>;
        if constexpr (std::is_same_v<T, intent::ToggleHelp>) {
          state_.show_help = !state_.show_help;
        } else if constexpr (std::is_same_v<T, intent::Screenshot>) {
          screenshot_request_ = i.path;  // taken once this frame is drawn
        } else if constexpr (std::is_same_v<T, intent::SaveSession>) {
          try {
            save_session(s, i.path);
            state_.status = "saved " + i.path;
          } catch (const std::exception& e) {
            state_.error = e.what();
          }
        } else if constexpr (std::is_same_v<T, intent::LoadSession>) {
          try {
            s = load_session(i.path);
            state_.keep_display = true;
            state_.selected = state_.dragging = -1;
            if (!s.store.empty()) open(s.store);
            clamp_windows(s.windows, extent());
            sync_closeups();
          } catch (const std::exception& e) {
            state_.error = e.what();
          }
        } else if constexpr (std::is_same_v<T, intent::Open>) {
          try {
            open(i.path);
          } catch (const std::exception& e) {
            state_.error = e.what();
          }
        } else if (!store_) {
          return;  // the rest needs a store
        } else if constexpr (std::is_same_v<T, intent::StepPart>) {
          if (n > 0) state_.part = i.wrap ? ((state_.part + i.delta) % n + n) % n : std::clamp(state_.part + i.delta, 0, n - 1);
        } else if constexpr (std::is_same_v<T, intent::SetPart>) {
          state_.part = std::clamp(i.part, 0, std::max(0, n - 1));
        } else if constexpr (std::is_same_v<T, intent::SetLevel>) {
          set_level(i.level);
        } else if constexpr (std::is_same_v<T, intent::AddWindow>) {
          const int k = add_window(s.windows, i.sample, extent());
          if (k >= 0) {
            state_.selected = state_.dragging = k;
            state_.drag_offset = i.sample - glm::vec2(s.windows[k].x, s.windows[k].y);
          }
        } else if constexpr (std::is_same_v<T, intent::Press>) {
          state_.selected = state_.dragging = i.window;
          state_.drag_offset = i.sample - glm::vec2(s.windows[i.window].x, s.windows[i.window].y);
        } else if constexpr (std::is_same_v<T, intent::DragTo>) {
          const glm::vec2 at = i.sample - state_.drag_offset;
          drag_window(s.windows, state_.dragging, static_cast<int>(std::lround(at.x)), static_cast<int>(std::lround(at.y)),
                      s.linked, extent());
        } else if constexpr (std::is_same_v<T, intent::Release>) {
          state_.dragging = -1;
        } else if constexpr (std::is_same_v<T, intent::RemoveWindow>) {
          remove_window(s.windows, i.window, state_.selected);
          state_.dragging = -1;
        } else if constexpr (std::is_same_v<T, intent::SetR>) {
          if (i.window >= 0 && i.window < static_cast<int>(s.windows.size()))
            s.windows[i.window].levels_up = std::clamp(i.r, 0, s.context_level);
        } else if constexpr (std::is_same_v<T, intent::Pin>) {
          if (i.window >= 0 && i.window < static_cast<int>(s.windows.size())) s.windows[i.window].pinned = i.part;
        } else if constexpr (std::is_same_v<T, intent::ZoomAt>) {
          if (i.screen.x < 0) state_.view.zoom_by(i.factor);
          else state_.view.zoom_at(i.screen, i.factor);
        } else if constexpr (std::is_same_v<T, intent::Pan>) {
          state_.view.pan(i.screen_delta);
        } else if constexpr (std::is_same_v<T, intent::Fit>) {
          state_.view.fit(extent().width, extent().height);
        } else if constexpr (std::is_same_v<T, intent::TogglePlay>) {
          state_.playing = !state_.playing;
        } else if constexpr (std::is_same_v<T, intent::AutoContrast>) {
          images_->contrast_source.reset();
        } else if constexpr (std::is_same_v<T, intent::ExportCloseup>) {
          const auto& src = images_->closeups[i.window]->image.source();
          if (!src) return;
          const RoiRequest req = request_of(s.windows[i.window]);
          Image img;
          img.width = src->width;
          img.height = src->height;
          img.channel_names = store_->reader->header(state_.part).channels;  // every channel, as the store names them
          if (static_cast<int>(img.channel_names.size()) != src->channels)
            img.channel_names = src->channels >= 3 ? std::vector<std::string>{"R", "G", "B"} : std::vector<std::string>{"Y"};
          img.planes.resize(src->data.size());
          const size_t px = static_cast<size_t>(src->width) * src->height;
          for (int ch = 0; ch < src->channels; ++ch)
            for (size_t k = 0; k < px; ++k) img.planes[ch * px + k] = src->data[k * src->channels + ch];
          char name[96];
          std::snprintf(name, sizeof name, "closeup_%d_slice%d_d%d_r%d.exr", i.window + 1, s.slice, req.level, req.levels_up);
          try {
            write_image(name, img, PixelType::kFloat);
            state_.status = std::string("wrote ") + name;
          } catch (const std::exception& e) {
            state_.error = e.what();
          }
        }
      },
      any);
  s.slice = dataset_slice(std::clamp(state_.part, 0, std::max(0, n - 1)));
  sync_closeups();
}

// --- interactive loop ---

void ViewerApp::draw_frame() {
  poll_async_build();
  const std::string drop = platform_.take_drop();
  if (!drop.empty()) apply(intent::Open{drop});
  platform_.new_frame();
  ImGui::NewFrame();
  panels_.clear();
  fills_.clear();
  images_->pass.begin_frame();
  std::vector<Intent> intents = key_intents(platform_.take_keys());
  if (state_.playing && parts() > 1 && now_s() - state_.last_step >= 1.0 / state_.session.fps) {
    intents.push_back(intent::StepPart{1, true});
    state_.last_step = now_s();
  }
  for (const Intent& i : intents) apply(i);
  intents.clear();
  request_images();
  const ImVec2 size = ImGui::GetIO().DisplaySize;
  const PanelLayout layout = panel_layout(size.x, size.y);
  for (std::vector<Intent> from : {draw_context_panel(layout.context), draw_closeups_panel(layout.closeups),
                                    draw_controls_panel(layout.controls)})
    for (Intent& i : from) intents.push_back(std::move(i));
  draw_help();
  draw_error();
  ImGui::Render();
  for (const Intent& i : intents) apply(i);
}

void ViewerApp::after_frame() {
  if (!screenshot_request_.empty()) {
    try {
      save_screenshot(screenshot_request_);
      state_.status = "wrote " + screenshot_request_;
    } catch (const std::exception& e) {
      state_.error = e.what();
    }
    screenshot_request_.clear();
  }
  if (!options_.state_file.empty()) write_state_file();
}

void ViewerApp::write_state_file() {
  // What a script waits for: the slice, the windows, the drag, the mouse as
  // ImGui saw it, and the frame count (written only when one changed).
  const Session& s = state_.session;
  nlohmann::json j;
  j["slice"] = s.slice;
  j["part"] = state_.part;
  j["context_level"] = s.context_level;
  j["dragging"] = state_.dragging;
  j["selected"] = state_.selected;
  const ImVec2 m = ImGui::IsMousePosValid() ? ImGui::GetIO().MousePos : ImVec2(-1, -1);
  j["mouse"] = {static_cast<int>(m.x), static_cast<int>(m.y)};
  j["mouse_down"] = ImGui::GetIO().MouseDown[0];
  j["windows"] = nlohmann::json::array();
  for (const QueryWindow& w : s.windows) j["windows"].push_back({w.x, w.y});
  j["busy"] = building_.valid() || (store_ && !store_->service->idle());
  j["readout"] = state_.readout;  // the sample (and map coordinates) under the mouse
  const std::string text = j.dump();
  if (text == last_state_) return;
  last_state_ = text;
  const std::string tmp = options_.state_file + ".tmp";
  std::ofstream(tmp) << text << "\n";
  std::rename(tmp.c_str(), options_.state_file.c_str());  // readers never see half a file
}

int ViewerApp::run() {
  while (!platform_.should_close() && !quit_requested) {
    const double t0 = now_s();
    // Idle (nothing playing, reconstructing or building): sleep until an
    // event. The service and the build wake the loop when a result arrives
    // (glfwPostEmptyEvent); the timeout only bounds how late a signal is seen.
    const bool busy = state_.playing || platform_.keys_pending() || state_.dragging >= 0;
    platform_.wait_events(busy ? 0 : 0.25);
    draw_frame();
    platform_.render(fills_);
    after_frame();
    platform_.swap();
    state_.frame_ms = 0.9 * state_.frame_ms + 0.1 * (now_s() - t0) * 1000.0;
  }
  return 0;
}

}  // namespace lw::viewer
