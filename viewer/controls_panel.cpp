// The controls panel: store facts, slice, context level, display settings
// (limits, gamma, colormap, channels) and the session buttons.
#include "viewer/viewer_app.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "common/image.h"
#include "viewer/panel_drawing.h"

namespace lw::viewer {

std::vector<Intent> ViewerApp::draw_controls_panel(const Rect& r) {
  std::vector<Intent> out;
  Session& s = state_.session;
  ImGui::SetNextWindowPos(ImVec2(r.x, r.y));
  ImGui::SetNextWindowSize(ImVec2(r.width, r.height));
  ImGui::Begin("Controls", nullptr, ImGuiWindowFlags_NoBackground | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse);
  note_panel("Controls", true);
  if (store_) {
    const PartHeader& h = store_->reader->header(0);
    ImGui::TextWrapped("%s: %dx%d, %d slice(s), %s, %s, L=%d", s.store.c_str(), h.original_width, h.original_height,
                       parts(), pixel_type_name(h.pixel_type), h.filter.c_str(), h.levels);
    int d = s.context_level;
    if (ImGui::SliderInt("context level", &d, 0, levels())) out.push_back(intent::SetLevel{d});
    if (parts() > 1) {
      int p = state_.part + 1;
      if (ImGui::SliderInt("slice", &p, 1, parts(), dataset_slice(state_.part) != state_.part ? "part %d" : "%d"))
        out.push_back(intent::SetPart{p - 1});
      if (ImGui::Button(state_.playing ? "Pause" : "Play")) out.push_back(intent::TogglePlay{});
      ImGui::SameLine();
      ImGui::SetNextItemWidth(120);
      ImGui::SliderFloat("fps", &s.fps, 0.5f, 30.f, "%.1f");
    }
    const int n = static_cast<int>(s.windows.size());
    if (state_.selected >= 0 && state_.selected < n) {
      const int i = state_.selected;
      QueryWindow& w = s.windows[i];
      ImGui::Text("window %d", i + 1);
      int rr = w.levels_up;
      if (ImGui::SliderInt("window r", &rr, 0, s.context_level)) out.push_back(intent::SetR{i, rr});
      ImGui::SliderFloat("coefficients used", &w.keep, 0.001f, 1.f, "%.3f", ImGuiSliderFlags_Logarithmic);
      if (ImGui::Button("remove")) out.push_back(intent::RemoveWindow{i});
      if (parts() > 1) {
        ImGui::SameLine();
        if (w.pinned < 0) {
          if (ImGui::Button("pin this slice")) out.push_back(intent::Pin{i, dataset_slice(state_.part)});
        } else if (ImGui::Button("unpin")) {
          out.push_back(intent::Pin{i, -1});
        }
      }
      ImGui::SameLine();
      if (ImGui::Checkbox("own limits", &w.own_limits) && w.own_limits) {
        w.low = s.display.low;
        w.high = s.display.high;
      }
      if (w.own_limits)
        ImGui::DragFloatRange2("window limits", &w.low, &w.high, std::max(0.01f, (images_->hist_hi - images_->hist_lo) / 500.f));
    }
    ImGui::Checkbox("link windows", &s.linked);
    ImGui::SameLine();
    ImGui::Checkbox("1:1 close-ups", &s.one_to_one);
    ImGui::SameLine();
    ImGui::Checkbox("linear", &s.display.linear);
    // Two close-up numbers (-1: none) on one row.
    const auto pair_row = [n](const char* a_label, const char* b_label, int* a, int* b) {
      ImGui::SetNextItemWidth(80);
      ImGui::InputInt(a_label, a);
      ImGui::SameLine();
      ImGui::SetNextItemWidth(80);
      ImGui::InputInt(b_label, b);
      *a = std::clamp(*a, -1, n - 1);
      *b = std::clamp(*b, -1, n - 1);
    };
    pair_row("diff A", "B##diff", &s.diff_a, &s.diff_b);
    pair_row("swipe A", "B##swipe", &s.swipe_a, &s.swipe_b);
    ImGui::Separator();
    DisplaySettings& ds = s.display;
    ImGui::DragFloatRange2("limits", &ds.low, &ds.high, std::max(0.01f, (images_->hist_hi - images_->hist_lo) / 500.f));
    if (ImGui::IsItemEdited()) s.auto_contrast = false;
    ImGui::SameLine();
    if (ImGui::Checkbox("auto", &s.auto_contrast)) out.push_back(intent::AutoContrast{});
    ImGui::SliderFloat("gamma", &ds.gamma, 0.2f, 5.f, "%.2f", ImGuiSliderFlags_Logarithmic);
    if (ImGui::BeginCombo("colormap", ds.colormap.c_str())) {
      for (const std::string& c : colormap_names())
        if (ImGui::Selectable(c.c_str(), c == ds.colormap)) ds.colormap = c;
      ImGui::EndCombo();
    }
    draw_channel_pick(ds);
    if (!images_->histogram.empty())
      ImGui::PlotHistogram("##hist", images_->histogram.data(), static_cast<int>(images_->histogram.size()), 0, nullptr, 0.f,
                           FLT_MAX, ImVec2(r.width - 20, 50));
    ImGui::TextUnformatted(state_.readout.c_str());
  }
  ImGui::Separator();
  if (ImGui::Button("Screenshot")) {
    char name[64];
    std::snprintf(name, sizeof name, "lenswave-view-%lld.png", static_cast<long long>(std::time(nullptr)));
    out.push_back(intent::Screenshot{name});
  }
  ImGui::SameLine();
  ImGui::SetNextItemWidth(140);
  ImGui::InputText("##session", state_.session_path, sizeof state_.session_path);
  ImGui::SameLine();
  if (ImGui::Button("Save")) out.push_back(intent::SaveSession{state_.session_path});
  ImGui::SameLine();
  if (ImGui::Button("Load")) out.push_back(intent::LoadSession{state_.session_path});
  ImGui::SameLine();
  if (ImGui::Button("Help (F1)")) out.push_back(intent::ToggleHelp{});
  if (!state_.status.empty()) ImGui::TextWrapped("%s", state_.status.c_str());
  ImGui::End();
  return out;
}

void ViewerApp::draw_channel_pick(DisplaySettings& ds) {
  // One channel (through the colormap) or three as R, G, B, of any number.
  if (!store_) return;
  const std::vector<std::string>& names = store_->reader->header(state_.part).channels;
  const int n = static_cast<int>(names.size());
  if (n < 2) return;
  std::vector<int> shown = shown_channels(ds, n);
  bool rgb = shown.size() == 3;
  if (n >= 3 && ImGui::Checkbox("RGB of channels", &rgb)) {
    shown = rgb ? std::vector<int>{0, 1, 2} : std::vector<int>{shown[0]};
    ds.channels = shown;
  }
  static const char* kLabels[3] = {"R", "G", "B"};
  for (size_t i = 0; i < shown.size(); ++i) {
    if (i > 0) ImGui::SameLine();
    ImGui::SetNextItemWidth(rgb ? 100.f : 150.f);
    const std::string label = std::string(rgb ? kLabels[i] : "channel") + "##pick" + std::to_string(i);
    if (ImGui::BeginCombo(label.c_str(), names[shown[i]].c_str())) {
      for (int c = 0; c < n; ++c)
        if (ImGui::Selectable((names[c] + "##" + std::to_string(c)).c_str(), c == shown[i])) {
          shown[i] = c;
          ds.channels = shown;
        }
      ImGui::EndCombo();
    }
  }
}

}  // namespace lw::viewer
