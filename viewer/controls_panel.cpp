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
#include "viewer/url_display.h"

namespace lw::viewer {

std::vector<Intent> ViewerApp::draw_controls_panel(const Rect& r) {
  std::vector<Intent> out;
  Session& s = state_.session;
  ImGui::SetNextWindowPos(ImVec2(r.x, r.y));
  ImGui::SetNextWindowSize(ImVec2(r.width, r.height));
  ImGui::Begin("Controls", nullptr, ImGuiWindowFlags_NoBackground | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse);
  note_panel("Controls", true);
  // Open a store by path or URL (http://, https://, s3://): in the
  // background; if it fails, why (one line) and the old store stays.
  ImGui::SetNextItemWidth(std::max(120.f, r.width - 130));
  const bool enter = ImGui::InputTextWithHint("##url", "store path or URL (https://, s3://)", state_.url, sizeof state_.url,
                                              ImGuiInputTextFlags_EnterReturnsTrue);
  const ImVec2 f0 = ImGui::GetItemRectMin(), f1 = ImGui::GetItemRectMax();
  state_.url_field = {f0.x, f0.y, f1.x - f0.x, f1.y - f0.y};
  state_.url_active = ImGui::IsItemActive();
  ImGui::SameLine();
  if ((ImGui::Button("Open URL") || enter) && state_.url[0]) out.push_back(intent::OpenUrl{state_.url});
  if (!state_.url_error.empty()) ImGui::TextColored(ImVec4(1.f, 0.45f, 0.4f, 1.f), "%s", state_.url_error.c_str());
  if (store_) {
    const PartHeader& h = store_->reader->header(0);
    ImGui::TextWrapped("%s: %dx%d, %d slice(s), %s, %s, L=%d", mask_credentials(s.store).c_str(), h.original_width, h.original_height,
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
    // Comparisons: two labelled pickers per row ("off" or a close-up).
    const auto pick = [n](const char* label, int* v, const char* tip) {
      ImGui::SetNextItemWidth(110);
      char shown[32] = "off";
      if (*v >= 0 && *v < n) std::snprintf(shown, sizeof shown, "close-up %d", *v + 1);
      if (ImGui::BeginCombo(label, shown)) {
        if (ImGui::Selectable("off", *v < 0)) *v = -1;
        for (int k = 0; k < n; ++k) {
          char item[32];
          std::snprintf(item, sizeof item, "close-up %d", k + 1);
          if (ImGui::Selectable(item, *v == k)) *v = k;
        }
        ImGui::EndCombo();
      }
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", tip);
      *v = std::clamp(*v, -1, n - 1);
    };
    pick("difference A", &s.diff_a, "Difference cell: close-up A minus close-up B (same r), limits +-max |A - B|. off: no cell.");
    ImGui::SameLine();
    pick("minus B##diff", &s.diff_b, "The close-up subtracted from A. off: no cell.");
    pick("swipe left A", &s.swipe_a, "Swipe cell: close-up A left of a divider, B right of it (same r); click or drag in the cell to move it. off: no cell.");
    ImGui::SameLine();
    pick("right B##swipe", &s.swipe_b, "The close-up right of the swipe divider. off: no cell.");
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
    if (!images_->histogram.empty()) draw_histogram(r.width - 20, 60);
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
  if (!state_.status.empty()) ImGui::TextWrapped("%s", mask_credentials(state_.status).c_str());
  ImGui::End();
  return out;
}

void ViewerApp::draw_histogram(float width, float height) {
  // Log counts (a mostly black slice still shows its other values), over
  // the data range, with the contrast limits drawn on it.
  const std::vector<float>& bins = images_->histogram;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p = ImGui::GetCursorScreenPos();
  ImGui::Dummy(ImVec2(width, height));
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Histogram of the shown channels (log counts) over %g..%g; lines: the contrast limits", images_->hist_lo,
                      images_->hist_hi);
  dl->AddRectFilled(p, ImVec2(p.x + width, p.y + height), IM_COL32(20, 20, 24, 255));
  float top = 0;
  for (const float b : bins) top = std::max(top, std::log1p(b));
  const float bw = width / static_cast<float>(bins.size());
  for (size_t k = 0; k < bins.size(); ++k) {
    if (bins[k] <= 0 || top <= 0) continue;
    const float h = height * std::log1p(bins[k]) / top;
    dl->AddRectFilled(ImVec2(p.x + k * bw, p.y + height - h), ImVec2(p.x + (k + 1) * bw - 1, p.y + height),
                      IM_COL32(170, 170, 180, 255));
  }
  const float span = images_->hist_hi - images_->hist_lo;
  for (const float v : {state_.session.display.low, state_.session.display.high}) {
    const float x = p.x + width * std::clamp((v - images_->hist_lo) / span, 0.f, 1.f);
    dl->AddLine(ImVec2(x, p.y), ImVec2(x, p.y + height), IM_COL32(255, 200, 60, 255), 2);
  }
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
