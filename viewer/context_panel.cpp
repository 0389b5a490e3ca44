// The context panel: the coarse image at the context level, the close-ups
// outlined on it, clicks and drags that add, pick and move them.
#include "viewer/viewer_app.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "viewer/panel_drawing.h"

namespace lw::viewer {

std::vector<Intent> ViewerApp::draw_context_panel(const Rect& r) {
  std::vector<Intent> out;
  const Session& s = state_.session;
  ImGui::SetNextWindowPos(ImVec2(r.x, r.y));
  ImGui::SetNextWindowSize(ImVec2(r.width, r.height));
  ImGui::Begin("Context", nullptr,
               ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove |
                   ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse |
                   ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_NoBackground);  // the clear colour shows around
  note_panel("Context");
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  ImGui::InvisibleButton("canvas", avail, ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                                              ImGuiButtonFlags_MouseButtonMiddle);
  const ContextExtent c = extent();
  if (!store_ || c.width <= 0) {
    dl->AddText(ImVec2(p0.x + 20, p0.y + 20), IM_COL32(200, 200, 200, 255),
                building_.valid() ? state_.status.c_str()
                                  : "Drop a Lenswave store or an image here, or start with: lenswave-view STORE");
    ImGui::End();
    return out;
  }
  ViewMapping& view = state_.view;
  view.set_frame(gv(p0), gv(avail), c.width, c.height);
  state_.context_canvas = {p0.x, p0.y, avail.x, avail.y};
  // The overview, then the tiles of the draw level over it (those not yet
  // decoded leave the overview's coarser samples showing), clipped to the
  // image: a coarser level's last sample may reach a little past its edge.
  const glm::vec2 i0 = view.to_screen({0, 0}), i1 = view.to_screen({static_cast<float>(c.width), static_cast<float>(c.height)});
  const ImVec2 clip0(std::max(p0.x, i0.x), std::max(p0.y, i0.y));
  dl->PushClipRect(clip0, ImVec2(std::max(clip0.x, std::min(p0.x + avail.x, i1.x)), std::max(clip0.y, std::min(p0.y + avail.y, i1.y))),
                   true);
  if (images_->context.ready() && !images_->overview_covered) {
    const auto& src = images_->context.source();
    const float k = static_cast<float>(1 << std::max(0, images_->overview_level - s.context_level));
    images_->pass.draw(dl, images_->context, im(view.to_screen({0, 0})),
                       im(view.to_screen({static_cast<float>(src->width) * k, static_cast<float>(src->height) * k})));
  }
  for (const TileDraw& t : images_->tile_draws)
    images_->pass.draw(dl, *t.image, im(view.to_screen({t.x, t.y})), im(view.to_screen({t.x + t.width, t.y + t.height})));
  dl->PopClipRect();
  dl->PushClipRect(p0, ImVec2(p0.x + avail.x, p0.y + avail.y), true);
  // Query windows, numbered in close-up order.
  for (size_t i = 0; i < s.windows.size(); ++i) {
    const QueryWindow& w = s.windows[i];
    const ImVec2 a = im(view.to_screen({w.x, w.y}));
    const ImVec2 b = im(view.to_screen({w.x + kWindowSize, w.y + kWindowSize}));
    dl->AddRect(a, b, color_of(static_cast<int>(i)), 0, 0, static_cast<int>(i) == state_.selected ? 3.f : 1.5f);
    char label[48];
    std::snprintf(label, sizeof label, "%zu  r=%d%s", i + 1, std::min(w.levels_up, s.context_level),
                  w.pinned >= 0 ? "  pinned" : "");
    dl->AddText(ImVec2(a.x + 2, a.y - 15), color_of(static_cast<int>(i)), label);
  }
  dl->PopClipRect();

  // Mouse: left adds / drags windows, right or middle drag pans, the wheel
  // moves through the slices (ctrl + wheel zooms).
  ImGuiIO& io = ImGui::GetIO();
  const glm::vec2 mouse = view.to_sample(gv(io.MousePos));
  if (ImGui::IsItemHovered()) {
    if (io.MouseWheel != 0) {
      if (io.KeyCtrl) out.push_back(intent::ZoomAt{gv(io.MousePos), io.MouseWheel > 0 ? 1.25f : 0.8f});
      else out.push_back(intent::StepPart{io.MouseWheel > 0 ? -1 : 1});
    }
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
      const int hit = window_at(s.windows, mouse);
      if (hit >= 0) out.push_back(intent::Press{hit, mouse});
      else out.push_back(intent::AddWindow{mouse});
    }
    // Readout: the finest sample drawn under the cursor (a tile's, else the
    // overview's), at level-0 coordinates.
    bool read = false;
    for (const TileDraw& t : images_->tile_draws) {
      if (mouse.x < t.x || mouse.y < t.y || mouse.x >= t.x + t.width || mouse.y >= t.y + t.height) continue;
      const auto& src = t.image->source();
      const float k = t.width / static_cast<float>(src->width);
      const int sx = std::clamp(static_cast<int>((mouse.x - t.x) / k), 0, src->width - 1);
      const int sy = std::clamp(static_cast<int>((mouse.y - t.y) / k), 0, src->height - 1);
      const int level = images_->draw_level;
      state_.readout = readout_of(*src, sx, sy, level, static_cast<int>(t.x / k) + sx, static_cast<int>(t.y / k) + sy);
      read = true;
      break;
    }
    const auto& src = images_->context.source();
    const int level = images_->overview_level;
    const float k = static_cast<float>(1 << std::max(0, level - s.context_level));
    const int ix = static_cast<int>(std::floor(mouse.x / k)), iy = static_cast<int>(std::floor(mouse.y / k));
    if (!read && src && mouse.x >= 0 && mouse.y >= 0 && ix < src->width && iy < src->height)
      state_.readout = readout_of(*src, ix, iy, std::max(level, s.context_level), ix, iy);
  }
  if (state_.dragging >= 0) {
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) out.push_back(intent::DragTo{mouse});
    else out.push_back(intent::Release{});
  }
  if (ImGui::IsItemActive() && (ImGui::IsMouseDragging(ImGuiMouseButton_Right) || ImGui::IsMouseDragging(ImGuiMouseButton_Middle)))
    out.push_back(intent::Pan{gv(io.MouseDelta)});
  draw_scale_bar(dl, scale_bar(store_->units, s.context_level, view.scale(), 150), ImVec2(p0.x + 14, p0.y + avail.y - 34));
  char info[160];
  const bool decoding = !store_->service->idle();  // tiles or close-ups on the way
  std::snprintf(info, sizeof info, "slice %d/%d   context level %d (%dx%d)%s   %.1f ms/frame", state_.part + 1, parts(),
                s.context_level, c.width, c.height, decoding ? "   decoding..." : "", state_.frame_ms);
  const ImVec2 at(p0.x + 6, p0.y + avail.y - 18), ts = ImGui::CalcTextSize(info);
  dl->AddRectFilled(ImVec2(at.x - 4, at.y - 2), ImVec2(at.x + ts.x + 4, at.y + ts.y + 2), IM_COL32(0, 0, 0, 170));
  dl->AddText(at, IM_COL32(230, 230, 230, 255), info);
  ImGui::End();
  return out;
}

}  // namespace lw::viewer
