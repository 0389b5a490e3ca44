#include "viewer/platform.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <GL/gl.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <atomic>
#include <stdexcept>

namespace lw::viewer {
namespace {

std::string glfw_error;
void on_glfw_error(int, const char* what) { glfw_error = what; }
std::atomic<bool> glfw_up{false};
// True while the UI sleeps in glfwWaitEvents*: only then does a wake need
// an X event (each one is a round trip through the X server, and results
// arrive dozens per frame while scrubbing). A result that lands between the
// UI's last look and its sleep waits at most the sleep's timeout.
std::atomic<bool> ui_waiting{false};

}  // namespace

Platform::Platform(int width, int height, bool visible) {
  glfwSetErrorCallback(on_glfw_error);
  if (!glfwInit()) throw std::runtime_error("cannot start GLFW (" + glfw_error + "); is there a display? try xvfb-run");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, visible ? GLFW_TRUE : GLFW_FALSE);
  window_ = glfwCreateWindow(width, height, "Lenswave", nullptr, nullptr);
  if (!window_) {
    glfwTerminate();
    throw std::runtime_error("cannot create an OpenGL 3.3 core window (" + glfw_error + ")");
  }
  glfw_up = true;
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(1);
  glfwSetWindowUserPointer(window_, this);
  glfwSetDropCallback(window_, on_drop);
  glfwSetKeyCallback(window_, on_key);  // before ImGui, which chains to it
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // layout is ours, not a file in the cwd
  ImGui::StyleColorsDark();
  ImGui::GetStyle().Colors[ImGuiCol_WindowBg].w = 1.f;  // opaque panels: less blending for a software GL
  ImGui_ImplGlfw_InitForOpenGL(window_, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
}

Platform::~Platform() {
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfw_up = false;
  glfwDestroyWindow(window_);
  glfwTerminate();
}

void Platform::wake() {
  if (glfw_up && ui_waiting.exchange(false)) glfwPostEmptyEvent();
}

void Platform::on_drop(GLFWwindow* w, int count, const char** paths) {
  if (count > 0) static_cast<Platform*>(glfwGetWindowUserPointer(w))->drop_ = paths[0];
}

void Platform::on_key(GLFWwindow* w, int key, int, int action, int) {
  if (action == GLFW_PRESS || action == GLFW_REPEAT) static_cast<Platform*>(glfwGetWindowUserPointer(w))->keys_.push_back(key);
}

bool Platform::should_close() const { return glfwWindowShouldClose(window_); }

void Platform::wait_events(double timeout) {
  if (timeout <= 0) {
    glfwPollEvents();
    return;
  }
  ui_waiting = true;
  glfwWaitEventsTimeout(timeout);
  ui_waiting = false;
}

void Platform::new_frame() {
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
}

void Platform::render(const std::vector<Fill>& fills) {
  int w, h;
  glfwGetFramebufferSize(window_, &w, &h);
  glViewport(0, 0, w, h);
  glClearColor(0.08f, 0.08f, 0.09f, 1.f);
  glClear(GL_COLOR_BUFFER_BIT);
  // Panel backgrounds as clears, not as ImGui quads: llvmpipe clears whole
  // tiles for almost nothing, while a blended quad costs a shaded, blended
  // fragment per pixel (about a third of a 1600x900 frame's raster time).
  // The result is the same pixels: an opaque ImU32 colour either way.
  const ImVec2 scale = ImGui::GetIO().DisplayFramebufferScale;
  glEnable(GL_SCISSOR_TEST);
  for (const Fill& f : fills) {
    const int x0 = static_cast<int>(f.x * scale.x + 0.5f), x1 = static_cast<int>((f.x + f.width) * scale.x + 0.5f);
    const int y0 = static_cast<int>(f.y * scale.y + 0.5f), y1 = static_cast<int>((f.y + f.height) * scale.y + 0.5f);
    glScissor(x0, h - y1, x1 - x0, y1 - y0);
    const ImVec4 c = ImGui::ColorConvertU32ToFloat4(f.colour);
    glClearColor(c.x, c.y, c.z, 1.f);
    glClear(GL_COLOR_BUFFER_BIT);
  }
  glDisable(GL_SCISSOR_TEST);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

void Platform::swap() { glfwSwapBuffers(window_); }
void Platform::framebuffer_size(int& w, int& h) const { glfwGetFramebufferSize(window_, &w, &h); }
void Platform::set_vsync(bool on) { glfwSwapInterval(on ? 1 : 0); }

std::vector<int> Platform::take_keys() {
  std::vector<int> k;
  k.swap(keys_);
  return k;
}

std::string Platform::take_drop() {
  std::string d;
  d.swap(drop_);
  return d;
}

}  // namespace lw::viewer
