// GPU side of a displayed image: the float samples in one texture and their
// display mapping (shaders/display.frag), rendered into an RGBA8 texture
// that ImGui draws. Re-rendered only when the samples or settings change.
#pragma once
#define GLFW_INCLUDE_NONE
#define GL_GLEXT_PROTOTYPES
#include <GL/glcorearb.h>

#include <memory>
#include <string>

#include "viewer/display_mapping.h"
#include "viewer/reconstruction_service.h"

namespace lw::viewer {

// The display shader and colormap textures, shared by every GlImage.
class DisplayPass {
 public:
  DisplayPass();  // needs a current GL 3.3 context; throws std::runtime_error
  ~DisplayPass();
  void run(GLuint samples, int channels, int width, int height, const DisplaySettings& d, GLuint fbo);

 private:
  GLuint program_ = 0, vao_ = 0, lut_ = 0;
  std::string lut_name_;
};

class GlImage {
 public:
  GlImage() = default;
  ~GlImage();
  GlImage(const GlImage&) = delete;
  GlImage& operator=(const GlImage&) = delete;

  // Shows `image` with `d`; keeps the previous picture while image is null.
  void update(const std::shared_ptr<const ViewImage>& image, const DisplaySettings& d, DisplayPass& pass);
  bool ready() const { return source_ != nullptr; }
  GLuint texture() const { return display_; }
  const std::shared_ptr<const ViewImage>& source() const { return source_; }

 private:
  std::shared_ptr<const ViewImage> source_;
  DisplaySettings shown_;
  GLuint samples_ = 0, display_ = 0, fbo_ = 0;
  int w_ = 0, h_ = 0;
};

}  // namespace lw::viewer
