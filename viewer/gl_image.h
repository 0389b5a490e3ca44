// GPU side of a displayed image: the raw sample values of the channels it
// shows, as a float texture (R32F for one channel, RGB32F for three), mapped
// for display per screen pixel by the display pass (viewer/display_pass.h,
// shaders/display.frag.glsl). Uploaded only when the samples or the shown
// channels change: new contrast limits, gamma or colormap cost no upload.
#pragma once
#define GLFW_INCLUDE_NONE
#define GL_GLEXT_PROTOTYPES
#include <GL/glcorearb.h>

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
  const DisplaySettings& settings() const { return shown_; }
  int shown_channel_count() const { return static_cast<int>(channels_.size()); }

 private:
  std::shared_ptr<const ViewImage> source_;
  DisplaySettings shown_;
  std::vector<int> channels_;  // of source_, in the texture
  std::vector<float> gathered_;
  GLuint texture_ = 0;
  int w_ = 0, h_ = 0, texture_channels_ = 0;
  bool linear_ = false;
};

}  // namespace lw::viewer
