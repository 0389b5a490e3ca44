// What the panels and keys ask for. Panels draw and return intents; the app
// applies them in one place (ViewerApp::apply), after the frame's panels,
// so that drawing never changes what is being drawn halfway.
#pragma once
#include <glm/vec2.hpp>
#include <string>
#include <variant>

namespace lw::viewer::intent {

struct StepPart { int delta; bool wrap = false; };  // previous / next slices
struct SetPart { int part; };
struct SetLevel { int level; };
struct AddWindow { glm::vec2 sample; };              // context samples
struct Press { int window; glm::vec2 sample; };      // selects it and starts a drag
struct DragTo { glm::vec2 sample; };
struct Release {};
struct RemoveWindow { int window; };
struct SetR { int window; int r; };
struct Pin { int window; int part; };                // -1: unpin
struct ZoomAt { glm::vec2 screen; float factor; };
struct Pan { glm::vec2 screen_delta; };
struct Fit {};
struct TogglePlay {};
struct ToggleHelp {};
struct AutoContrast {};                              // take the limits from the context again
struct Screenshot { std::string path; };
struct SaveSession { std::string path; };
struct LoadSession { std::string path; };
struct ExportCloseup { int window; };
struct Open { std::string path; };
struct OpenUrl { std::string location; };            // the "Open URL" field: errors shown beside it

}  // namespace lw::viewer::intent

namespace lw::viewer {
using Intent = std::variant<intent::StepPart, intent::SetPart, intent::SetLevel, intent::AddWindow, intent::Press,
                            intent::DragTo, intent::Release, intent::RemoveWindow, intent::SetR, intent::Pin,
                            intent::ZoomAt, intent::Pan, intent::Fit, intent::TogglePlay, intent::ToggleHelp,
                            intent::AutoContrast, intent::Screenshot, intent::SaveSession, intent::LoadSession,
                            intent::ExportCloseup, intent::Open, intent::OpenUrl>;
}  // namespace lw::viewer
