// Drawing helpers the viewer's panels share (ImGui only, no state).
#pragma once
#include <imgui.h>

#include <algorithm>
#include <chrono>

#include <glm/glm.hpp>

#include "viewer/scale_bar.h"

namespace lw::viewer {

// Close-up i's outline and tab colour.
inline ImU32 color_of(int i) {
  static const ImU32 kColors[] = {IM_COL32(255, 80, 80, 255),  IM_COL32(80, 200, 255, 255), IM_COL32(120, 230, 90, 255),
                                  IM_COL32(255, 200, 40, 255), IM_COL32(220, 110, 255, 255), IM_COL32(255, 140, 60, 255),
                                  IM_COL32(60, 255, 200, 255), IM_COL32(255, 255, 255, 255)};
  return kColors[i % 8];
}

inline double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
inline ImVec2 im(glm::vec2 v) { return ImVec2(v.x, v.y); }
inline glm::vec2 gv(ImVec2 v) { return glm::vec2(v.x, v.y); }

inline void draw_scale_bar(ImDrawList* dl, const ScaleBar& b, ImVec2 at) {
  if (b.pixels <= 0) return;
  const ImVec2 ts = ImGui::CalcTextSize(b.label.c_str());
  dl->AddRectFilled(ImVec2(at.x - 4, at.y - ts.y - 6), ImVec2(at.x + std::max(b.pixels, ts.x) + 4, at.y + 6),
                    IM_COL32(0, 0, 0, 170));
  dl->AddLine(ImVec2(at.x, at.y), ImVec2(at.x + b.pixels, at.y), IM_COL32(255, 255, 255, 255), 3.f);
  dl->AddText(ImVec2(at.x, at.y - ts.y - 4), IM_COL32(255, 255, 255, 255), b.label.c_str());
}

// The same on one line (under a close-up): the bar, then its length.
inline void draw_scale_bar_inline(ImDrawList* dl, const ScaleBar& b, ImVec2 at, float height) {
  if (b.pixels <= 0) return;
  const ImVec2 ts = ImGui::CalcTextSize(b.label.c_str());
  const float y = at.y + height * 0.5f;
  dl->AddLine(ImVec2(at.x, y), ImVec2(at.x + b.pixels, y), IM_COL32(255, 255, 255, 255), 3.f);
  dl->AddText(ImVec2(at.x + b.pixels + 6, at.y + (height - ts.y) * 0.5f), IM_COL32(230, 230, 230, 255), b.label.c_str());
}

}  // namespace lw::viewer
