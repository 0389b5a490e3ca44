// What can happen to the query windows, on the windows alone (no GL, no
// ImGui): add, hit-test, drag (alone or linked), remove, clamp to the
// image, and rescale when the context level changes. Positions are in
// samples of the context level d; windows are kWindowSize square.
#pragma once
#include <glm/vec2.hpp>
#include <vector>

#include "viewer/session.h"

namespace lw::viewer {

// The context the windows live on: its size in samples of level d.
struct ContextExtent {
  int width = 0, height = 0, level = 0;
  bool holds_a_window() const { return width >= kWindowSize && height >= kWindowSize; }
};

using Windows = std::vector<QueryWindow>;

// Keeps every window inside the image and its r at most d.
void clamp_windows(Windows& w, const ContextExtent& c);
// The topmost (last drawn) window under `sample`, or -1.
int window_at(const Windows& w, glm::vec2 sample);
// A new window centred on `sample` (r = min(2, d)), clamped; its index, or
// -1 when `sample` is outside the image or the image is smaller than a window.
int add_window(Windows& w, glm::vec2 sample, const ContextExtent& c);
// Moves window i so that its top-left is (x, y), clamped to the image.
// Linked: every window moves by the same offset, as far as the one nearest
// the edge allows, so the group keeps its shape.
void drag_window(Windows& w, int i, int x, int y, bool linked, const ContextExtent& c);
// Removes window i; `selected` follows (-1 if it was the one removed).
void remove_window(Windows& w, int i, int& selected);
// The level went from `from` to `to`: each window keeps its centre at
// level 0 and stays kWindowSize samples of the new level.
void rescale_windows(Windows& w, int from, int to);

}  // namespace lw::viewer
