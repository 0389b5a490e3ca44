// Which levels of a store the context panel uses: the default context level
// (the finest that fits the panel), the small whole-level overview drawn
// under the tiles (and the source of auto contrast), and the level whose
// tiles are drawn at the current zoom (about one sample per screen pixel:
// a zoomed-out view of a fine level costs what a coarser one does). No GL.
#pragma once
#include "store/part_header.h"

namespace lw::viewer {

// The overview is at most this many samples (512 x 512).
constexpr long long kOverviewSamples = 512 * 512;

// The finest level whose original extent has at most twice the panel's
// pixels, but not finer than min(2, levels): the close-ups need levels above
// them to zoom into, and a small image's level 0 is its own close-up.
int default_context_level(const PartHeader& h, float panel_width, float panel_height);

// The finest level >= d of at most kOverviewSamples samples (else the
// coarsest level): the context's stand-in while its tiles are on the way.
int overview_level(const PartHeader& h, int d);

// The level whose samples are drawn at `scale` screen pixels per level-d
// sample: d when magnified, else the coarsest level with at least one
// sample per screen pixel, at most `levels`.
int draw_level(int d, float scale, int levels);

}  // namespace lw::viewer
