// The focus+context viewer (Hasan et al. section 6): a context image at a
// chosen level, movable 32x32 query windows each reconstructed at its own
// level, slice scrubbing, comparison and display controls. Displays and
// interacts only: every reconstruction goes through ReconstructionService.
#pragma once
#include <glm/vec2.hpp>

#include <future>
#include <memory>
#include <string>
#include <vector>

#include "viewer/gl_image.h"
#include "viewer/reconstruction_service.h"
#include "viewer/session.h"

struct GLFWwindow;

namespace lw::viewer {

struct ViewerOptions {
  std::string store;         // store or plain image to open ("" : none)
  std::string session;       // session JSON to load
  int width = 1600, height = 900;
  int slice = -1, context_level = -1;          // -1: keep the session's / default
  std::vector<QueryWindow> windows;            // --roi X,Y,R
  std::string colormap;
  bool one_to_one = false;
  bool hidden = false;       // scripted modes still render a real window
};

class ViewerApp {
 public:
  explicit ViewerApp(const ViewerOptions& options);  // throws std::runtime_error (no GL 3.3, ...)
  ~ViewerApp();

  int run();                                      // interactive loop
  int screenshot(const std::string& png_path);    // one frame, saved with a .json layout sidecar
  int bench(int frames);                          // scrub `frames` slices, print median and p95

 private:
  struct CloseupSlot {
    GlImage image;
    float sx = 0, sy = 0, size = 0;  // where it was drawn (screen pixels; square)
  };

  void open(const std::string& path);
  void open_store(const std::string& path);
  void poll_async_build();
  void set_context_level(int d);
  void clamp_windows();
  void request_images();
  void draw_frame();
  void draw_context_panel(float x, float y, float w, float h);
  void draw_closeups_panel(float x, float y, float w, float h);
  void draw_controls_panel(float x, float y, float w, float h);
  void draw_help();
  void handle_keys();
  void save_screenshot(const std::string& path);  // PNG plus PNG.json (save_layout)
  void save_layout(const std::string& path) const;
  RoiRequest request_of(const QueryWindow& w) const;
  CloseupRequest closeup_of(const QueryWindow& w) const { return {request_of(w), w.keep}; }
  int context_width() const;
  int context_height() const;
  int slices() const;
  int levels() const;
  void render_and_swap();

  ViewerOptions options_;
  GLFWwindow* window_ = nullptr;
  std::unique_ptr<DisplayPass> pass_;
  std::shared_ptr<const StoreReader> store_;
  std::unique_ptr<ReconstructionService> service_;
  Session session_;
  GlImage context_image_;
  std::vector<std::unique_ptr<CloseupSlot>> closeups_;
  GlImage difference_image_;
  std::shared_ptr<const ViewImage> difference_;
  const ViewImage* diff_sources_[2] = {nullptr, nullptr};
  float diff_limit_ = 1e-6f;
  std::shared_ptr<const ViewImage> contrast_source_;  // context the auto contrast was taken from
  std::vector<float> histogram_;
  float hist_lo_ = 0, hist_hi_ = 1;
  // Context view: zoom 1 = fit; centre in context samples; a sample s is
  // drawn at screen point origin + s * scale.
  float zoom_ = 1;
  glm::vec2 center_{0, 0}, origin_{0, 0};
  float ctx_scale_ = 1;
  int selected_ = -1, dragging_ = -1;
  float drag_dx_ = 0, drag_dy_ = 0;
  bool playing_ = false, show_help_ = false;
  bool keep_display_ = false;  // the next open keeps the session's display settings
  double last_step_ = 0;
  std::string error_, status_;
  std::string readout_;
  std::string pending_drop_;
  std::vector<int> pending_keys_;  // GLFW keys pressed since the last frame
  std::string screenshot_request_;  // saved after the current frame is drawn
  std::future<std::string> building_;  // plain image being built into a temporary store
  double frame_ms_ = 0;
  char session_path_[256] = "session.json";
  friend void drop_callback(GLFWwindow*, int, const char**);
  friend void key_callback(GLFWwindow*, int, int, int, int);
};

}  // namespace lw::viewer
