// The platform a frame runs on, set up and torn down in one place (RAII):
// GLFW, a window with an OpenGL 3.3 core context, Dear ImGui and its GLFW
// and OpenGL 3 backends. Dropped files and key presses are queued for the
// frame that follows (ImGui 1.86 samples key state once per frame, so a
// quick tap could fall between two frames).
#pragma once
#include <string>
#include <vector>

struct GLFWwindow;

namespace lw::viewer {

class Platform {
 public:
  Platform(int width, int height, bool visible);  // throws std::runtime_error (no display, no GL 3.3)
  ~Platform();
  Platform(const Platform&) = delete;
  Platform& operator=(const Platform&) = delete;

  GLFWwindow* window() const { return window_; }
  bool should_close() const;
  // Waits for an event (or `timeout` seconds; 0: returns at once).
  void wait_events(double timeout);
  void new_frame();              // ImGui's backends
  // A panel's background, filled by a scissored clear before ImGui draws
  // (screen pixels, top-left origin; colour as ImGui's ImU32).
  struct Fill {
    float x, y, width, height;
    unsigned colour;
  };
  // Clear, the fills, ImGui's draw data, into the back buffer.
  void render(const std::vector<Fill>& fills = {});
  void swap();
  void framebuffer_size(int& w, int& h) const;
  void set_vsync(bool on);

  std::vector<int> take_keys();  // GLFW keys pressed or repeated since the last call
  std::string take_drop();       // the last file dropped on the window ("" if none)
  bool keys_pending() const { return !keys_.empty(); }

  // Wakes wait_events from any thread (glfwPostEmptyEvent).
  static void wake();

 private:
  static void on_drop(GLFWwindow* w, int count, const char** paths);
  static void on_key(GLFWwindow* w, int key, int scancode, int action, int mods);
  GLFWwindow* window_ = nullptr;
  std::vector<int> keys_;
  std::string drop_;
};

}  // namespace lw::viewer
