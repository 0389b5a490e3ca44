// The focus+context viewer (Hasan et al. section 6): a context image at a
// chosen level, movable 32x32 query windows each reconstructed at its own
// level, slice scrubbing, comparison and display controls. Displays and
// interacts only: every reconstruction goes through ReconstructionService.
//
// Shaped like a Dear ImGui application: the state is plain structs
// (ViewerState, OpenStore, GpuImages); one draw function per panel returns
// intents (viewer/intents.h) that ViewerApp::apply carries out in one place;
// the view mapping (viewer/view_mapping.h), the window operations
// (viewer/window_ops.h) and the layout (viewer/layout.h) are plain code
// without GL, tested on their own; the platform is RAII (viewer/platform.h);
// the scripted modes (screenshot, frame bench, layout JSON) are in
// viewer/scripted_modes.cpp, apart from the interactive loop.
#pragma once
#include <glm/vec2.hpp>

#include <future>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "viewer/display_pass.h"
#include "viewer/gl_image.h"
#include "viewer/intents.h"
#include "viewer/layout.h"
#include "viewer/platform.h"
#include "viewer/reconstruction_service.h"
#include "viewer/scale_bar.h"
#include "viewer/session.h"
#include "viewer/view_mapping.h"
#include "viewer/window_ops.h"

namespace lw::viewer {

struct ViewerOptions {
  std::string store;         // store or plain image to open ("" : none)
  std::string session;       // session JSON to load
  int width = 1600, height = 900;
  int slice = -1, context_level = -1;          // dataset slice; -1: keep the session's / default
  std::vector<QueryWindow> windows;            // --roi X,Y,R
  std::string colormap;
  std::vector<int> channels;  // --channels (empty: the session's / default)
  std::string unit;          // name of the store's spacing unit ("" : "units")
  bool one_to_one = false;
  bool linear = false;       // display interpolation
  bool hidden = false;       // scripted modes still render a real window
  std::string state_file;    // written after every frame that changed it (scripts, tests)
};

// A private folder under the temporary directory, removed with everything
// in it when this goes (plain images are built into one).
class TempDir {
 public:
  TempDir();  // throws std::runtime_error
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// The open store, its reconstruction service, and where it came from.
struct OpenStore {
  std::unique_ptr<TempDir> temp;  // a store built from a plain image lives here (destroyed last)
  std::shared_ptr<const StoreReader> reader;
  std::unique_ptr<ReconstructionService> service;
  Units units;
  ~OpenStore() { service.reset(); }
};

// What is shown and how the user is interacting with it.
struct ViewerState {
  Session session;   // store, level, windows, display (session.slice: the dataset slice, kept in step)
  int part = 0;      // the store part on screen
  ViewMapping view;
  int selected = -1, dragging = -1;
  glm::vec2 drag_offset{0, 0};  // cursor minus the dragged window's top-left, in samples
  bool playing = false, show_help = false;
  bool keep_display = false;    // the next open keeps the session's display settings
  bool from_session = false;    // the next open keeps the session's level, slice and windows
  double last_step = 0;
  std::string error, status, readout;
  double frame_ms = 0;
  char session_path[256] = "session.json";
  char url[1024] = "";          // the "Open URL" field
  std::string url_error;        // why the last URL did not open (one line, credentials masked)
  Rect context_canvas;          // where the context panel drew its image last frame (screen)
  Rect url_field;               // where the "Open URL" field is (screen; scripts click it)
  bool url_active = false;      // the field has the keyboard (scripts type only then)
};

// a - b of two shown images, with symmetric limits +-max |a - b| and no
// gamma; computed again only when a or b changes.
class DifferenceImage {
 public:
  // Keeps the last difference while a or b is missing or their sizes differ.
  void update(const std::shared_ptr<const ViewImage>& a, const std::shared_ptr<const ViewImage>& b,
              const DisplaySettings& shown);
  const std::shared_ptr<const ViewImage>& first() const { return a_; }  // the a of `image`
  float limit() const { return limit_; }  // `image` shows -limit..limit
  GlImage image;

 private:
  std::shared_ptr<const ViewImage> a_, b_;  // the sources of `image`
  float limit_ = 1e-6f;
};

// GL images of what is on screen, and where the frame put things.
struct CloseupImages {
  GlImage image, pinned;
  DifferenceImage difference;  // image - pinned
  Rect drawn;  // screen pixels
  // The window `image` shows; while the current one is not decoded
  // (`approximate`), the cell shows the context's coarser samples of it.
  RoiRequest shown_for{-1, 0, 0, 0, 0, 0};
  float shown_keep = 1;
  bool approximate = false;
};
// A context tile on the GPU, and where it goes (level-d samples).
struct TileDraw {
  const GlImage* image;
  float x, y, width, height;
};
struct GpuImages {
  DisplayPass pass;  // draws every image below (its programs outlive them: declared first)
  GlImage context;   // the overview: a small whole level (overview_level), under the tiles
  int overview_level = -1, draw_level = -1;
  std::map<std::tuple<int, int, int>, std::unique_ptr<GlImage>> tiles;  // (level, column, row) of the part shown
  std::vector<TileDraw> tile_draws;  // this frame's, over the overview
  int tiles_missing = 0;             // visible tiles of this slice not decoded yet
  bool overview_covered = false;     // every visible tile is drawn: the overview under them is not
  std::vector<std::unique_ptr<CloseupImages>> closeups;
  DifferenceImage ab_difference;  // close-up diff_a minus close-up diff_b
  std::shared_ptr<const ViewImage> contrast_source;  // context the auto contrast was taken from
  std::vector<int> contrast_channels;                 // of contrast_source, the shown ones
  std::vector<float> histogram;
  float hist_lo = 0, hist_hi = 1;
};

// A comparison cell the close-ups panel drew this frame, for the layout JSON.
struct ComparisonCell {
  enum Kind { kPinned = 1, kPinnedDifference = 2, kSwipe = 3, kDifference = 4 } kind;
  int window;        // the close-up (pinned, pinned difference) or A (swipe, difference)
  Rect drawn;        // screen pixels
  float divider = 0; // swipe: the divider's screen x
  float limit = 0;   // differences: shown with limits -limit..limit
};

class ViewerApp {
 public:
  explicit ViewerApp(const ViewerOptions& options);  // throws std::runtime_error (no GL 3.3, ...)
  ~ViewerApp();

  int run();                                      // interactive loop
  int screenshot(const std::string& png_path);    // one frame, saved with a .json layout sidecar
  int bench(int frames);                          // scrub `frames` slices, print median and p95

 private:
  // setup
  void open(const std::string& path);
  void show_store(std::unique_ptr<StoreReader> reader, const std::string& path, std::unique_ptr<TempDir> temp);
  void poll_async_build();
  void open_url(const std::string& url);  // in the background; a failure leaves the old store
  void poll_url_open();
  void wait_for_build();
  void apply_start_options();
  // state
  ContextExtent extent() const;
  int parts() const;
  int levels() const;
  int dataset_slice(int part) const;
  RoiRequest request_of(const QueryWindow& w) const;
  CloseupRequest closeup_of(const QueryWindow& w) const { return {request_of(w), w.keep}; }
  DisplaySettings display_of(const QueryWindow& w) const;
  void set_level(int d);
  void sync_closeups();
  void request_images();
  void request_context_tiles();  // the visible tiles of the draw level, a margin, the neighbours' tiles
  // panels: draw, and say what the user asked for
  std::vector<Intent> draw_context_panel(const Rect& r);
  std::vector<Intent> draw_closeups_panel(const Rect& r);
  std::vector<Intent> draw_controls_panel(const Rect& r);
  void draw_channel_pick(DisplaySettings& ds);  // in the controls panel
  void draw_histogram(float width, float height);  // in the controls panel
  // The readout of sample (sx, sy) of `src`, which is sample (lx, ly) of `level`.
  std::string readout_of(const ViewImage& src, int sx, int sy, int level, int lx, int ly) const;
  void draw_help();
  void draw_error();
  std::vector<Intent> key_intents(const std::vector<int>& keys);
  void apply(const Intent& i);
  // Inside Begin/End: where ImGui put it; `fill`: its background is drawn
  // as a clear (a panel begun with ImGuiWindowFlags_NoBackground).
  void note_panel(const char* name, bool fill = false);
  // frames
  void draw_frame();
  void after_frame();  // screenshot requests, state file
  void save_screenshot(const std::string& path);
  void save_layout(const std::string& path) const;
  void write_state_file();

  ViewerOptions options_;
  Platform platform_;
  ViewerState state_;
  std::unique_ptr<OpenStore> store_;
  std::unique_ptr<GpuImages> images_ = std::make_unique<GpuImages>();
  std::vector<std::pair<std::string, Rect>> panels_;  // drawn this frame
  std::vector<Platform::Fill> fills_;                 // panel backgrounds this frame
  std::vector<ComparisonCell> comparisons_;           // comparison cells drawn this frame
  std::string screenshot_request_;                   // saved after the current frame is drawn
  std::unique_ptr<TempDir> building_dir_;            // destroyed after building_ (declared before it)
  std::future<std::string> building_;                // plain image being built into a temporary store
  std::future<std::unique_ptr<StoreReader>> opening_; // a URL (or path) from the "Open URL" field
  std::string opening_location_;
  std::string last_state_;
  bool start_options_applied_ = false;
};

}  // namespace lw::viewer
