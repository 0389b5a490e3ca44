// The keyboard help and the error dialog.
#include "viewer/viewer_app.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "viewer/panel_drawing.h"
#include "viewer/url_display.h"

namespace lw::viewer {

void ViewerApp::draw_help() {
  if (!state_.show_help) return;
  const ImVec2 ds = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(ds.x * 0.5f, ds.y * 0.5f), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::Begin("Shortcuts", &state_.show_help, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse);
  note_panel("Shortcuts");
  const char* lines[] = {
      "click on the image      add a 32x32 query window",  "drag a window           move it (all, when linked)",
      "Delete                  remove the selected window", "1 .. 9                  r of the selected window",
      "wheel / Up / Down       previous / next slice",      "PageUp / PageDown       10 slices back / on",
      "Space                   play / pause",               "[  ]                    context level down / up",
      "ctrl + wheel, + -       zoom;  right drag: pan",     "Home                    fit the image",
      "L                       nearest / linear display",   "F12                     screenshot",
      "F1                      this help",
      "Open URL (controls)     a store by path or http(s):// / s3:// URL"};
  for (const char* l : lines) ImGui::TextUnformatted(l);
  ImGui::End();
}

void ViewerApp::draw_error() {
  if (!state_.error.empty()) ImGui::OpenPopup("Error");
  if (ImGui::BeginPopupModal("Error", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    note_panel("Error");
    ImGui::TextUnformatted(mask_credentials(state_.error).c_str());  // a URL's password never shows
    if (ImGui::Button("OK")) {
      state_.error.clear();
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
}

}  // namespace lw::viewer
