// What a viewer session is, saved and loaded as JSON: the store, slice,
// context level, query windows and display settings (interpolation
// included).
#pragma once
#include <string>
#include <vector>

#include "viewer/display_mapping.h"

namespace lw::viewer {

constexpr int kWindowSize = 32;  // query windows are 32x32 context samples (seed section 6.1)

struct QueryWindow {
  int x = 0, y = 0;   // top-left, in samples of the context level
  int levels_up = 1;  // r: reconstructed r levels up, (32 * 2^r)^2 samples
  float keep = 1;     // fraction of the window's coefficients used (the largest; 1: all)
  int pinned = -1;    // dataset slice shown beside this one, with the difference (-1: none)
  bool own_limits = false;  // contrast limits of its own (else the session's, linked across close-ups)
  float low = 0, high = 0;
};

struct Session {
  std::string store;
  int slice = 0;
  int context_level = 2;
  std::vector<QueryWindow> windows;
  DisplaySettings display;
  bool auto_contrast = true;
  bool linked = false;       // moving one window moves all by the same offset
  bool one_to_one = false;   // close-ups at 1 screen pixel per sample
  int diff_a = -1, diff_b = -1;    // two close-ups of the same r shown as a difference (-1: off)
  int swipe_a = -1, swipe_b = -1;  // two close-ups of the same r in one swipe view (-1: off)
  float swipe_at = 0.5f;           // the divider, 0..1 across
  float fps = 4;
};

// Throws std::runtime_error with the file and reason.
void save_session(const Session& s, const std::string& path);
Session load_session(const std::string& path);

}  // namespace lw::viewer
