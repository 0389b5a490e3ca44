// The display pass: draws a GlImage (raw values in a float texture) through
// the GLSL of shaders/display.*.glsl (contrast limits, gamma, colormap or
// RGB of the picked channels; nearest or linear by the texture's filter).
//
// Drawn through ImGui: draw() adds a callback that switches to the display
// program (the way ImGui's examples change shaders), the image quad from
// ImGui's own vertex buffer, and ImGui's reset callback. The program uses
// ImGui's attribute locations, read from ImGui's program the first time a
// callback runs. Blending is off for the image: the output is opaque, and
// llvmpipe shades opaque fragments without reading the framebuffer back.
#pragma once
#include <imgui.h>

#include <deque>
#include <map>
#include <string>

#include "viewer/gl_image.h"

namespace lw::viewer {

class DisplayPass {
 public:
  DisplayPass() = default;
  ~DisplayPass();
  DisplayPass(const DisplayPass&) = delete;
  DisplayPass& operator=(const DisplayPass&) = delete;

  // Forgets the previous frame's draws (call before a frame's panels).
  void begin_frame() { draws_.clear(); }
  // Adds `image` to `dl` over the screen rectangle a..b, its part uv0..uv1,
  // with the settings it was last updated with.
  void draw(ImDrawList* dl, const GlImage& image, ImVec2 a, ImVec2 b, ImVec2 uv0 = {0, 0}, ImVec2 uv1 = {1, 1});

 private:
  struct Program {
    GLuint id = 0;
    GLint proj = -1, samples = -1, colormap = -1, low = -1, scale = -1, inv_gamma = -1;
  };
  struct Draw {
    DisplayPass* pass;
    int variant;  // bit 0: RGB, bit 1: colormap, bit 2: gamma
    float low, scale, inv_gamma;
    std::string colormap;
  };
  static void on_draw(const ImDrawList*, const ImDrawCmd* cmd);
  const Program& program(int variant);
  GLuint colormap_texture(const std::string& name);

  std::deque<Draw> draws_;  // this frame's, alive until ImGui renders them (stable addresses)
  std::map<int, Program> programs_;
  std::map<std::string, GLuint> colormaps_;
  GLint attrib_position_ = -1, attrib_uv_ = -1, attrib_color_ = -1;
};

}  // namespace lw::viewer
