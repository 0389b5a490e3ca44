// GPU side of a displayed image: its samples mapped for display
// (display_mapping.h, on the CPU) into an RGBA8 texture that ImGui draws,
// sampled nearest or linear (bilinear between the samples' colours) by the
// fragment shader. Re-mapped only when the samples or the settings change.
//
// Why on the CPU: a GL pass per image (the previous design) costs a scene
// flush per completed close-up under llvmpipe (Xvfb, software GL), and
// mapping in a custom fragment shader at screen resolution made frames
// scale with the window (32 ms at 800x450, 107 ms at 1600x900 in one loaded
// run): llvmpipe draws plain RGBA8 quads much faster than a custom shader,
// and faster still without blending (draw() turns it off for the image).
#pragma once
#define GLFW_INCLUDE_NONE
#define GL_GLEXT_PROTOTYPES
#include <GL/glcorearb.h>
#include <imgui.h>

#include <memory>
#include <vector>

#include "viewer/display_mapping.h"
#include "viewer/reconstruction_service.h"

namespace lw::viewer {

class GlImage {
 public:
  GlImage() = default;
  ~GlImage();
  GlImage(const GlImage&) = delete;
  GlImage& operator=(const GlImage&) = delete;

  // Shows `image` with `d`; keeps the previous samples while image is null.
  void update(const std::shared_ptr<const ViewImage>& image, const DisplaySettings& d);
  bool ready() const { return source_ != nullptr; }
  GLuint texture() const { return texture_; }
  const std::shared_ptr<const ViewImage>& source() const { return source_; }
  // Adds it to `dl` over the screen rectangle a..b, showing its part uv0..uv1.
  void draw(ImDrawList* dl, ImVec2 a, ImVec2 b, ImVec2 uv0 = {0, 0}, ImVec2 uv1 = {1, 1}) const;

 private:
  std::shared_ptr<const ViewImage> source_;
  DisplaySettings shown_;
  std::vector<unsigned char> rgba_;
  GLuint texture_ = 0;
  int w_ = 0, h_ = 0;
};

}  // namespace lw::viewer
