#include "viewer/view_mapping.h"

#include <algorithm>
#include <cmath>

namespace lw::viewer {

void ViewMapping::set_frame(glm::vec2 panel_pos, glm::vec2 panel_size, int w, int h) {
  fit_ = (w > 0 && h > 0) ? std::min(panel_size.x / w, panel_size.y / h) : 1.f;
  panel_center_ = panel_pos + panel_size * 0.5f;
  update();
}

void ViewMapping::update() {
  scale_ = fit_ * zoom_;
  origin_ = panel_center_ - center_ * scale_;
}

void ViewMapping::fit(int w, int h) {
  zoom_ = 1;
  center_ = glm::vec2(w, h) * 0.5f;
  update();
}

void ViewMapping::zoom_at(glm::vec2 screen, float factor) {
  const glm::vec2 s = to_sample(screen);
  zoom_ = std::clamp(zoom_ * factor, kMinZoom, kMaxZoom);
  scale_ = fit_ * zoom_;
  center_ = s - (screen - panel_center_) / scale_;
  update();
}

void ViewMapping::zoom_by(float factor) { zoom_at(panel_center_, factor); }

void ViewMapping::pan(glm::vec2 d) {
  center_ -= d / scale_;
  update();
}

void ViewMapping::change_level(int from, int to) {
  center_ *= static_cast<float>(std::ldexp(1.0, from - to));
  update();
}

}  // namespace lw::viewer
