// [SECTION] index
//   setup ..................... ViewerApp(), TempDir, open, show_store, builds
//   state ..................... extent, requests, set_level, request_images
//   panels .................... note_panel here; each panel in its own file:
//                               context_panel.cpp, closeups_panel.cpp,
//                               controls_panel.cpp, help_panel.cpp (help,
//                               error), readout.cpp (the value readout)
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
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "store/store.h"
#include "io/image_io.h"
#include "pipeline/store_build.h"
#include "viewer/context_levels.h"
#include "viewer/panel_drawing.h"
#include "viewer/url_display.h"
#include "wavelet/parallel.h"

namespace lw::viewer {
namespace {

// SIGINT / SIGTERM end the loop like closing the window, so destructors run
// (and a temporary store is removed).
std::atomic<bool> quit_requested{false};
void on_signal(int) { quit_requested = true; }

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
    state_.from_session = true;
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

namespace {

// A new session's first close-up: a window at the centre of the context.
void add_centre_window(std::vector<QueryWindow>& windows, const ContextExtent& c) {
  if (!c.holds_a_window()) return;
  QueryWindow w;
  w.x = (c.width - kWindowSize) / 2;
  w.y = (c.height - kWindowSize) / 2;
  w.levels_up = std::min(w.levels_up, c.level);
  windows.push_back(w);
}

}  // namespace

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

void ViewerApp::open_url(const std::string& location) {
  // Opening a remote store reads its header over the network: off the UI
  // thread, so frames keep coming; the old store stays until it succeeds.
  if (opening_.valid()) return;  // one at a time
  state_.url_error.clear();
  opening_location_ = location;
  state_.status = "opening " + mask_credentials(location) + " ...";
  opening_ = std::async(std::launch::async, [location] {
    std::unique_ptr<StoreReader> r = lw::open_store(location);
    Platform::wake();
    return r;
  });
}

void ViewerApp::poll_url_open() {
  if (!opening_.valid() || opening_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
  state_.status.clear();
  try {
    std::unique_ptr<StoreReader> reader = opening_.get();
    state_.selected = state_.dragging = -1;
    show_store(std::move(reader), opening_location_, nullptr);
    state_.url[0] = '\0';  // opened: the typed URL (and any credentials in it) leaves the screen
  } catch (const std::exception& e) {
    // One line, in the panel: the old store stays on screen.
    std::string why = mask_credentials(e.what());
    std::replace(why.begin(), why.end(), '\n', ' ');
    state_.url_error = why;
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
  // A session keeps its level, slice and windows; a store opened afresh
  // starts at the level that fits the context panel, on its middle slice
  // (as napari opens every axis at its middle), with one close-up at the
  // centre. --context-level, --slice and --roi override (apply_start_options).
  const bool from_session = state_.from_session;
  state_.from_session = false;
  if (!from_session || s.context_level < 0 || s.context_level > h.levels) {
    const PanelLayout layout = panel_layout(static_cast<float>(options_.width), static_cast<float>(options_.height));
    s.context_level = default_context_level(h, layout.context.width, layout.context.height);
  }
  state_.part = parts() / 2;
  if (from_session) {
    // The session names a dataset slice; a range store may not start at 0.
    state_.part = 0;
    for (int p = 0; p < parts(); ++p)
      if (store_->reader->header(p).slice == s.slice) state_.part = p;
  }
  s.slice = dataset_slice(state_.part);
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
  if (!from_session && s.windows.empty()) {
    add_centre_window(s.windows, extent());
    sync_closeups();
  }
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
  // The overview (a small whole level, the stand-in under the tiles) is
  // asked for first: there is always a coarser image at hand.
  const PartHeader& h = store_->reader->header(p);
  const int overview = overview_level(h, d);
  if (overview != images_->overview_level) {
    images_->overview_level = overview;
    images_->contrast_source.reset();
  }
  const std::shared_ptr<const ViewImage> context = service.context(p, overview);
  // Auto contrast and histogram follow the overview, over the shown
  // channels only; the limits are settled before anything is mapped.
  const auto& ctx = context ? context : images_->context.source();
  const std::vector<int> shown_now = ctx ? shown_channels(s.display, ctx->channels) : std::vector<int>{};
  if (ctx && (ctx != images_->contrast_source || shown_now != images_->contrast_channels)) {
    images_->contrast_source = ctx;
    images_->contrast_channels = shown_now;
    std::vector<float> values;
    values.reserve(static_cast<size_t>(ctx->width) * ctx->height * shown_now.size());
    for (size_t k = 0; k < static_cast<size_t>(ctx->width) * ctx->height; ++k)
      for (const int c : shown_now) values.push_back(ctx->data[k * ctx->channels + c]);
    images_->hist_lo = h.value_min;
    images_->hist_hi = h.value_max > h.value_min ? h.value_max : h.value_min + 1;
    images_->histogram = histogram(values, images_->hist_lo, images_->hist_hi, 64);
    if (s.auto_contrast) {
      // Percentiles of the shown channels, kept inside the data's own range
      // (a coarse approximation can ring past it at sharp edges).
      s.display.low = std::max(percentile(values, 0.5f), h.value_min);
      s.display.high = std::min(percentile(values, 99.5f), h.value_max);
      if (s.display.high <= s.display.low) s.display.high = s.display.low + 1;
    }
  }
  images_->context.update(context, s.display);
  request_context_tiles();
  std::vector<CloseupRequest> reqs;
  if (extent().holds_a_window())
    for (size_t i = 0; i < s.windows.size(); ++i) {
      const QueryWindow& w = s.windows[i];
      CloseupImages& c = *images_->closeups[i];
      const DisplaySettings shown = display_of(w);
      reqs.push_back(closeup_of(w));
      const RoiRequest& q = reqs.back().roi;
      const std::shared_ptr<const ViewImage> img = service.closeup(p, reqs.back());
      c.image.update(img, shown);
      if (img) {
        c.shown_for = q;
        c.shown_keep = w.keep;
      }
      // Another window than the one shown (new, moved, other r): until its
      // own samples arrive the cell shows the context's coarser ones. A
      // slice step keeps the last slice's close-up instead (same window).
      const RoiRequest& was = c.shown_for;
      c.approximate = !img && (was.level != q.level || was.x != q.x || was.y != q.y || was.levels_up != q.levels_up ||
                               c.shown_keep != w.keep || !c.image.ready());
      if (w.pinned < 0) continue;
      // The same window on the pinned slice, and current minus pinned.
      for (int q2 = 0; q2 < parts(); ++q2)
        if (dataset_slice(q2) == w.pinned) c.pinned.update(service.closeup(q2, reqs.back()), shown);
      c.difference.update(c.image.source(), c.pinned.source(), shown);
    }
  // Difference of two close-ups of the same size.
  const int a = s.diff_a, b = s.diff_b, n = static_cast<int>(images_->closeups.size());
  if (a >= 0 && b >= 0 && a < n && b < n && a != b)
    images_->ab_difference.update(images_->closeups[a]->image.source(), images_->closeups[b]->image.source(), s.display);
  // Neighbouring slices next, so scrubbing finds them ready.
  for (int ds : {1, -1, 2}) {
    const int next = p + ds;
    if (next >= 0 && next < parts()) service.prefetch(next, overview, reqs);
  }
  const std::string err = service.take_error();
  if (service.take_source_changed()) {
    // Replaced on its server: opened again, in the background (never mixed).
    open_url(state_.session.store);
    return;
  }
  if (!err.empty()) state_.error = err;
}

void ViewerApp::request_context_tiles() {
  // Where the context panel shows level d (last frame's mapping; the first
  // frame's from the layout), in samples of the draw level: about one per
  // screen pixel. Finer than the overview: tiles of it, the visible ones
  // first, then a margin of half a view each side and the neighbouring
  // slices' visible ones (prefetch); queued tiles no longer wanted dropped.
  ReconstructionService& service = *store_->service;
  const int p = state_.part, d = state_.session.context_level;
  images_->tile_draws.clear();
  images_->tiles_missing = 0;
  images_->overview_covered = false;
  Rect canvas = state_.context_canvas;
  if (canvas.width <= 0) {
    const ImVec2 size = ImGui::GetIO().DisplaySize;
    canvas = panel_layout(size.x, size.y).context;
    const ContextExtent c = extent();
    state_.view.set_frame({canvas.x, canvas.y}, {canvas.width, canvas.height}, c.width, c.height);
  }
  const int level = draw_level(d, state_.view.scale(), levels());
  images_->draw_level = level;
  std::set<std::tuple<int, int, int, int>> wanted;
  if (level >= images_->overview_level) {
    service.keep_tiles(wanted);
    return;
  }
  const float k = static_cast<float>(1 << (level - d));  // level-d samples per draw-level sample
  const glm::vec2 a = state_.view.to_sample({canvas.x, canvas.y}) / k;
  const glm::vec2 b = state_.view.to_sample({canvas.x + canvas.width, canvas.y + canvas.height}) / k;
  const glm::vec2 margin = (b - a) * 0.5f;
  const ContextTileGrid grid = service.tile_grid(p, level);
  const std::vector<ContextTile> visible = grid.covering(a.x, a.y, b.x, b.y);
  std::set<std::tuple<int, int, int>> shown;
  for (const ContextTile& t : visible) {
    wanted.insert({p, t.level, t.column, t.row});
    shown.insert({t.level, t.column, t.row});
    std::unique_ptr<GlImage>& gl = images_->tiles[{t.level, t.column, t.row}];
    if (!gl) gl = std::make_unique<GlImage>();
    // A tile of another slice stays on screen until this slice's arrives.
    const std::shared_ptr<const ViewImage> tile = service.tile(p, t, true);
    if (!tile) ++images_->tiles_missing;
    gl->update(tile, state_.session.display);
    if (!gl->ready()) continue;
    int x, y, w, h;
    grid.rect(t.column, t.row, &x, &y, &w, &h);
    images_->tile_draws.push_back({gl.get(), x * k, y * k, w * k, h * k});
  }
  // Under llvmpipe a frame's time is mostly fill: the overview is drawn
  // only where a tile is not on screen yet.
  images_->overview_covered = images_->tile_draws.size() == visible.size();
  for (const ContextTile& t : grid.covering(a.x - margin.x, a.y - margin.y, b.x + margin.x, b.y + margin.y))
    if (!shown.count({t.level, t.column, t.row})) {
      wanted.insert({p, t.level, t.column, t.row});
      service.tile(p, t, false);
    }
  for (const int ds : {1, -1}) {
    const int next = p + ds;
    if (next < 0 || next >= parts()) continue;
    for (const ContextTile& t : visible) {
      wanted.insert({next, t.level, t.column, t.row});
      service.tile(next, t, false);
    }
  }
  service.keep_tiles(wanted);
  // GL textures of tiles off screen go once there are more than a few
  // screens' worth (llvmpipe keeps them in main memory).
  if (images_->tiles.size() > 3 * shown.size() + 16)
    for (auto it = images_->tiles.begin(); it != images_->tiles.end();)
      it = shown.count(it->first) ? std::next(it) : images_->tiles.erase(it);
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
            state_.from_session = true;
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
        } else if constexpr (std::is_same_v<T, intent::OpenUrl>) {
          if (is_url(i.location)) {
            open_url(i.location);
          } else {
            try {
              state_.url_error.clear();
              open(i.location);
            } catch (const std::exception& e) {
              state_.url_error = mask_credentials(e.what());
            }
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
  poll_url_open();
  const std::string drop = platform_.take_drop();
  if (!drop.empty()) apply(intent::Open{drop});
  platform_.new_frame();
  ImGui::NewFrame();
  panels_.clear();
  fills_.clear();
  comparisons_.clear();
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
  j["busy"] = building_.valid() || opening_.valid() || (store_ && !store_->service->idle());
  j["url_error"] = state_.url_error;
  j["url_field"] = {state_.url_field.x, state_.url_field.y, state_.url_field.width, state_.url_field.height};
  j["url_active"] = state_.url_active;
  j["url_length"] = std::strlen(state_.url);  // not the text: it may hold credentials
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
