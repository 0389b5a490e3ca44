// The close-ups panel: each query window reconstructed at its own level,
// side by side, with its controls, readout and comparisons.
#include "viewer/viewer_app.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "viewer/panel_drawing.h"

namespace lw::viewer {

std::vector<Intent> ViewerApp::draw_closeups_panel(const Rect& r) {
  std::vector<Intent> out;
  const Session& s = state_.session;
  ImGui::SetNextWindowPos(ImVec2(r.x, r.y));
  ImGui::SetNextWindowSize(ImVec2(r.width, r.height));
  ImGui::Begin("Close-ups", nullptr, ImGuiWindowFlags_NoBackground | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse);
  note_panel("Close-ups", true);
  const int n = static_cast<int>(s.windows.size());
  // Cells in order: each window, then its pinned slice and the difference,
  // then the swipe of two close-ups. One on-screen size for all (every
  // window covers the same ground, 32 * 2^d level-0 pixels), chosen so that
  // every cell fits (layout.h), or one screen pixel per sample (the panel
  // scrolls when they do not fit).
  struct Cell {
    int window;
    int kind;  // 0 close-up, 1 pinned, 2 difference with the pinned slice, 3 swipe, 4 difference A - B
  };
  std::vector<Cell> cells;
  for (int i = 0; i < n; ++i) {
    cells.push_back({i, 0});
    if (s.windows[i].pinned >= 0) {
      cells.push_back({i, 1});
      cells.push_back({i, 2});
    }
  }
  const bool swipe = s.swipe_a >= 0 && s.swipe_b >= 0 && s.swipe_a < n && s.swipe_b < n && s.swipe_a != s.swipe_b &&
                     request_of(s.windows[s.swipe_a]).levels_up == request_of(s.windows[s.swipe_b]).levels_up;
  if (swipe) cells.push_back({s.swipe_a, 3});
  const bool ab = s.diff_a >= 0 && s.diff_b >= 0 && s.diff_a < n && s.diff_b < n && s.diff_a != s.diff_b &&
                  images_->ab_difference.image.ready() &&
                  images_->ab_difference.first() == images_->closeups[s.diff_a]->image.source();
  if (ab) cells.push_back({s.diff_a, 4});
  if (n == 0 && store_) {
    // Say how to add one.
    ImGui::TextWrapped("No close-ups yet. Click the context image (left) to add a 32x32 query window there; "
                       "drag it to move it, 0-9 set its r (levels up), Delete removes the selected one.");
    if (ImGui::Button("Keyboard help (F1)")) out.push_back(intent::ToggleHelp{});
  }
  const ImGuiStyle& style = ImGui::GetStyle();
  const float label_h = 2 * ImGui::GetFrameHeightWithSpacing();  // a label line, a scale-bar line
  const float gap = 8 + style.ItemSpacing.x;
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const CloseupGrid grid = closeup_grid(static_cast<int>(cells.size()), avail.x, avail.y, label_h, gap);
  // Leader lines: over the context on the foreground, inside this panel
  // beneath the close-ups (channel 0), so no line ever covers a close-up.
  ImDrawList* fg = ImGui::GetForegroundDrawList();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->ChannelsSplit(2);
  dl->ChannelsSetCurrent(1);
  float x = 0;
  for (size_t k = 0; k < cells.size(); ++k) {
    const Cell cell = cells[k];
    const QueryWindow& w = s.windows[cell.window];
    CloseupImages& c = *images_->closeups[cell.window];
    const RoiRequest req = request_of(w);
    const float size = s.one_to_one ? static_cast<float>(kWindowSize << req.levels_up) : grid.cell;
    if (k > 0 && (s.one_to_one ? x + size + gap <= avail.x : k % grid.columns != 0)) ImGui::SameLine(0, gap);
    else x = 0;
    x += size + gap;
    ImGui::BeginGroup();
    ImGui::PushID(static_cast<int>(k));
    const ImVec2 p = ImGui::GetCursorScreenPos();
    ImGui::Dummy(ImVec2(size, size));
    const bool hovered = ImGui::IsItemHovered();
    const ImVec2 q(p.x + size, p.y + size);
    const GlImage* shown = &c.image;
    if (cell.kind == 0) {
      if (c.approximate && images_->context.ready()) {
        // Not decoded yet: the overview's samples of the window, scaled up.
        const auto& src = images_->context.source();
        const float k = static_cast<float>(1 << std::max(0, images_->overview_level - s.context_level));
        const float u0 = w.x / k / src->width, v0 = w.y / k / src->height;
        const float u1 = (w.x + kWindowSize) / k / src->width, v1 = (w.y + kWindowSize) / k / src->height;
        images_->pass.draw(dl, images_->context, p, q, ImVec2(u0, v0), ImVec2(u1, v1));
      } else {
        images_->pass.draw(dl, c.image, p, q);
      }
      c.drawn = {p.x, p.y, size, size};
    } else if (cell.kind == 1) {
      images_->pass.draw(dl, c.pinned, p, q);
      shown = &c.pinned;
      comparisons_.push_back({ComparisonCell::kPinned, cell.window, {p.x, p.y, size, size}});
    } else if (cell.kind == 2) {
      images_->pass.draw(dl, c.difference.image, p, q);
      shown = &c.difference.image;
      comparisons_.push_back({ComparisonCell::kPinnedDifference, cell.window, {p.x, p.y, size, size}, 0, c.difference.limit()});
    } else if (cell.kind == 4) {
      images_->pass.draw(dl, images_->ab_difference.image, p, q);
      shown = &images_->ab_difference.image;
      comparisons_.push_back({ComparisonCell::kDifference, cell.window, {p.x, p.y, size, size}, 0, images_->ab_difference.limit()});
    } else {
      // Swipe: A left of the divider, B right of it.
      const float t = std::clamp(s.swipe_at, 0.f, 1.f), xs = p.x + size * t;
      comparisons_.push_back({ComparisonCell::kSwipe, cell.window, {p.x, p.y, size, size}, xs});
      images_->pass.draw(dl, c.image, p, ImVec2(xs, q.y), ImVec2(0, 0), ImVec2(t, 1));
      images_->pass.draw(dl, images_->closeups[s.swipe_b]->image, ImVec2(xs, p.y), q, ImVec2(t, 0), ImVec2(1, 1));
      dl->AddLine(ImVec2(xs, p.y), ImVec2(xs, q.y), IM_COL32(255, 255, 255, 220), 2);
      if (hovered && ImGui::IsMouseDown(ImGuiMouseButton_Left))
        state_.session.swipe_at = std::clamp((ImGui::GetIO().MousePos.x - p.x) / size, 0.f, 1.f);
    }
    // The frame stays outside the samples (a 2 px stroke centred 1.5 px out).
    const ImU32 frame = cell.kind >= 3 ? IM_COL32(255, 255, 255, 255) : color_of(cell.window);
    dl->AddRect(ImVec2(p.x - 2, p.y - 2), ImVec2(q.x + 2, q.y + 2), frame, 0, 0, 2);
    if (cell.kind == 0) {
      // Leader line from the query window to its close-up.
      const glm::vec2 f = state_.view.to_screen({w.x + kWindowSize, w.y + kWindowSize / 2.f});
      const ImVec2 to(p.x - 2, p.y + size / 2);
      const float t = to.x > f.x ? std::clamp((r.x - f.x) / (to.x - f.x), 0.f, 1.f) : 1.f;
      const ImVec2 edge(f.x + (to.x - f.x) * t, f.y + (to.y - f.y) * t);
      const ImU32 line = color_of(cell.window) & IM_COL32(255, 255, 255, 150);
      fg->AddLine(im(f), edge, line, 1.5f);
      dl->ChannelsSetCurrent(0);
      dl->AddLine(edge, to, line, 1.5f);
      dl->ChannelsSetCurrent(1);
    }
    if (hovered && shown->source() && cell.kind != 3) {
      const auto& src = shown->source();
      const ImVec2 m = ImGui::GetIO().MousePos;
      const int sx = std::clamp(static_cast<int>((m.x - p.x) / size * src->width), 0, src->width - 1);
      const int sy = std::clamp(static_cast<int>((m.y - p.y) / size * src->height), 0, src->height - 1);
      state_.readout = readout_of(*src, sx, sy, req.level - req.levels_up, (w.x << req.levels_up) + sx, (w.y << req.levels_up) + sy);
    }
    if (cell.kind == 0) {
      // Short labels in small cells, so a cell's group is never wider than its image.
      const bool wide = size >= 170;
      if (w.keep < 1 && wide) ImGui::Text("%d: r=%d, %.1f%%", cell.window + 1, req.levels_up, 100 * w.keep);
      else if (w.keep < 1) ImGui::Text("%d: %.1f%%", cell.window + 1, 100 * w.keep);
      else if (wide) ImGui::Text("%d: r=%d, %d^2", cell.window + 1, req.levels_up, kWindowSize << req.levels_up);
      else ImGui::Text("%d: r=%d", cell.window + 1, req.levels_up);
      ImGui::SameLine();
      if (ImGui::SmallButton(wide ? "export" : "exr")) out.push_back(intent::ExportCloseup{cell.window});
    } else if (cell.kind == 1) {
      ImGui::Text("%d: slice %d", cell.window + 1, w.pinned + 1);
    } else if (cell.kind == 2) {
      ImGui::Text("%d: this - slice %d", cell.window + 1, w.pinned + 1);
    } else if (cell.kind == 3) {
      ImGui::Text("swipe %d | %d", s.swipe_a + 1, s.swipe_b + 1);
    } else {
      ImGui::Text("%d - %d", s.diff_a + 1, s.diff_b + 1);
    }
    // The scale bar on its own line under the image, never over its samples.
    const ImVec2 bar_at = ImGui::GetCursorScreenPos();
    ImGui::Dummy(ImVec2(size, ImGui::GetFrameHeight()));
    draw_scale_bar_inline(dl, scale_bar(store_->units, req.level - req.levels_up, size / (kWindowSize << req.levels_up), size * 0.5f),
                          bar_at, ImGui::GetFrameHeight());
    ImGui::PopID();
    ImGui::EndGroup();
  }
  dl->ChannelsMerge();
  ImGui::End();
  return out;
}

}  // namespace lw::viewer
