// The context view's mapping between context samples and screen pixels:
// zoom (1 = the image fits the panel), the sample at the panel's centre,
// and from those the scale and origin of a frame. A sample s is drawn at
// origin + s * scale. No GL, no ImGui: tests drive it directly.
#pragma once
#include <glm/vec2.hpp>

namespace lw::viewer {

class ViewMapping {
 public:
  static constexpr float kMinZoom = 0.1f, kMaxZoom = 64.f;

  // The panel (screen pixels) and the image (samples) of this frame.
  void set_frame(glm::vec2 panel_pos, glm::vec2 panel_size, int image_width, int image_height);
  // Zoom 1, the image's centre in the panel's centre.
  void fit(int image_width, int image_height);
  // Zoom by `factor`, keeping the sample under `screen` where it is.
  void zoom_at(glm::vec2 screen, float factor);
  void zoom_by(float factor);  // about the panel's centre
  void pan(glm::vec2 screen_delta);
  // The context level changed from `from` to `to`: the same ground stays in view.
  void change_level(int from, int to);

  glm::vec2 to_screen(glm::vec2 sample) const { return origin_ + sample * scale_; }
  glm::vec2 to_sample(glm::vec2 screen) const { return (screen - origin_) / scale_; }
  float scale() const { return scale_; }  // screen pixels per context sample
  float zoom() const { return zoom_; }
  glm::vec2 center() const { return center_; }

 private:
  void update();
  float zoom_ = 1, fit_ = 1, scale_ = 1;
  glm::vec2 center_{0, 0}, origin_{0, 0}, panel_center_{0, 0};
};

}  // namespace lw::viewer
