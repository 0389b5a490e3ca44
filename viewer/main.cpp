// lenswave-view: the focus+context viewer. Interactive by default; with
// --screenshot or --bench-frames it renders in a real window and exits.
#include <CLI/CLI.hpp>
#include <malloc.h>

#include <cstdio>

#include "viewer/url_display.h"
#include "viewer/viewer_app.h"

int main(int argc, char** argv) {
  // Results (a close-up is 256 KiB and up) are allocated and freed all the
  // time while scrubbing; glibc maps each from the kernel and returns it on
  // free, so every new one page-faults in fresh zeroed pages (in a measured
  // scrub, more worker time than the reconstructions). Keep them in the heap.
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  CLI::App app{"lenswave-view: focus+context viewer of Lenswave stores (drop a store or an image on the window)"};
  lw::viewer::ViewerOptions o;
  std::string screenshot, size;
  std::vector<std::string> rois;
  int bench = 0;
  app.add_option("STORE", o.store, "Store (.lws or .exr) from 'lenswave build' (a path or an http://, https://, s3:// URL), or a plain image (built on the fly)");
  app.add_option("--session", o.session, "Session JSON to load (windows, levels, slice, display)");
  app.add_option("--screenshot", screenshot, "Render one frame to this PNG (plus PNG.json with the close-up layout) and exit");
  app.add_option("--size", size, "Window size WxH (default 1600x900)");
  app.add_option("--slice", o.slice, "Slice to show (0-based, as the dataset numbers it: a --slices 2-3 store holds 2 and 3)");
  app.add_option("--context-level", o.context_level, "Context level d");
  app.add_option("--roi", rois,
                 "Query window X,Y,R[,KEEP]: top-left at context level d, reconstructed R levels up, from the fraction "
                 "KEEP of its coefficients (default 1: all; repeatable)");
  app.add_option("--colormap", o.colormap, "gray, viridis, magma or inferno (one shown channel)");
  std::string channels;
  app.add_option("--channels", channels,
                 "Channels shown, 0-based: one (through the colormap) or three as R,G,B, e.g. 3 or 4,2,1 (default: 0, or 0,1,2)");
  app.add_flag("--one-to-one", o.one_to_one, "Show close-ups at one screen pixel per sample");
  std::string interpolation;
  app.add_option("--interpolation", interpolation, "Display interpolation: nearest (default) or linear")
      ->check(CLI::IsMember({"nearest", "linear"}));
  app.add_option("--unit", o.unit, "Name of the store's spacing unit for scale bars and readouts (default: units)");
  app.add_option("--state-file", o.state_file, "Write the viewer's state (slice, windows, mouse) as JSON after each frame that changes it");
  app.add_option("--bench-frames", bench, "Scrub N slices with 8 windows at r=3; print median and p95 frame time");
  CLI11_PARSE(app, argc, argv);
  o.linear = interpolation == "linear";
  if (!channels.empty()) {
    try {
      o.channels = lw::viewer::parse_channels(channels);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "lenswave-view: --channels: %s\n", e.what());
      return 2;
    }
  }
  if (!size.empty() && std::sscanf(size.c_str(), "%dx%d", &o.width, &o.height) != 2) {
    std::fprintf(stderr, "lenswave-view: --size wants WxH, got '%s'\n", size.c_str());
    return 2;
  }
  for (const std::string& r : rois) {
    lw::viewer::QueryWindow w;
    const int n = std::sscanf(r.c_str(), "%d,%d,%d,%f", &w.x, &w.y, &w.levels_up, &w.keep);
    if (n < 3 || !(w.keep > 0 && w.keep <= 1)) {
      std::fprintf(stderr, "lenswave-view: --roi wants X,Y,R or X,Y,R,KEEP (KEEP in (0, 1]), got '%s'\n", r.c_str());
      return 2;
    }
    o.windows.push_back(w);
  }
  try {
    lw::viewer::ViewerApp viewer(o);
    if (!screenshot.empty()) return viewer.screenshot(screenshot);
    if (bench > 0) return viewer.bench(bench);
    return viewer.run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lenswave-view: %s\n", lw::viewer::mask_credentials(e.what()).c_str());  // a URL's password never shows
    return 1;
  }
}
