// `lenswave tile`: surfaces between contours on adjacent slices (Meyers).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "cli/commands.h"
#include "tiling/contour_io.h"
#include "common/io_error.h"
#include "tiling/greedy_tiling.h"
#include "tiling/multires_tiling.h"
#include "tiling/optimal_tiling.h"

namespace lw::cli {

void add_tile(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "tile",
      "Tile contours on adjacent slices into a surface mesh.\n"
      "Contour files: one \"x y\" per line, a blank line between contours, \"z VALUE\" before a contour sets its\n"
      "height (default: its index in the whole stack, files in order); or JSON (*.json): {\"contours\": [{\"z\": 0, \"points\": [[x, y], ...]}]}.\n"
      "All contours of all files, in order, form the stack and each consecutive pair is tiled into one band of\n"
      "the mesh. Consecutive contours with the same z are one slice: the largest (by area) is tiled and the others\n"
      "are reported and left out (branching is not supported). 'lenswave contours' extracts contours from images.");
  auto files = std::make_shared<std::vector<std::string>>();
  auto stack = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto method = std::make_shared<std::string>("filterbank");
  auto cost = std::make_shared<std::string>("area");
  auto base = std::make_shared<int>(64);
  auto stats = std::make_shared<bool>(false);
  auto caps = std::make_shared<bool>(false);
  auto threshold = std::make_shared<double>(0.0);
  cmd->add_option("CONTOURS", *files, "Contour files (a pair A B, or a stack)");
  cmd->add_option("--stack", *stack, "A file holding a whole stack of contours (after any CONTOURS)");
  cmd->add_option("-o,--output", *out, "Mesh: .obj, .ply or .stl")->required();
  cmd->add_option("--method", *method,
                  "filterbank (multiresolution, default), wavelet (multiresolution, one wavelet at a time in "
                  "decreasing magnitude), fku (optimal, Fuchs-Kedem-Uselton), greedy-cs (Christiansen-Sederberg), "
                  "greedy-gd (Ganapathy-Dennehy)")
      ->check(CLI::IsMember({"filterbank", "wavelet", "fku", "greedy-cs", "greedy-gd"}));
  cmd->add_option("--threshold", *threshold,
                  "wavelet method: leave out a contour's wavelets smaller than F x its largest (Meyers Figure 12 "
                  "uses 0.005, 0.0025, 0.001); fewer vertices, less detail. Default 0: all")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_flag("--caps", *caps, "Close the surface at the first and last contour");
  cmd->add_option("--base", *base, "Base-case size of the multiresolution method (default 64)")->check(CLI::Range(4, 1 << 20));
  cmd->add_option("--cost", *cost, "Goal function: area (default) or span (total span length)")
      ->check(CLI::IsMember({"area", "span"}));
  cmd->add_flag("--stats", *stats, "Print one JSON line: cost, seconds, vertices, triangles, edges_examined");
  cmd->callback([=] {
    if (!stack->empty()) files->push_back(*stack);
    if (files->empty()) throw IoError(*out, "give contour files (a pair A B, or --stack FILE)");
    check_mesh_output(*out);  // before any work
    std::vector<tiling::Contour> contours;
    int read = 0;  // contours of the earlier files: a contour without z sits at its index in the whole stack
    for (const std::string& f : *files) {
      const std::vector<tiling::Contour> from_file = read_contours(f, read);
      read += static_cast<int>(from_file.size());
      for (const tiling::Contour& c : from_file) {
        // Several contours on one slice: keep the largest, say what was left out.
        if (!contours.empty() && contours.back().z == c.z) {
          tiling::Contour& kept = contours.back();
          const bool larger = std::fabs(tiling::signed_area(c.points)) > std::fabs(tiling::signed_area(kept.points));
          std::fprintf(stderr, "lenswave tile: %s: slice z=%g has several contours; tiling the largest, leaving out one of %zu points\n",
                       f.c_str(), c.z, larger ? kept.points.size() : c.points.size());
          if (larger) kept = c;
          continue;
        }
        contours.push_back(c);
      }
    }
    if (contours.size() < 2) throw IoError((*files)[0], "tiling needs at least two contours (two slices)");
    if (*threshold > 0 && *method != "wavelet")
      throw IoError((*files)[0], "--threshold applies to --method wavelet only");
    const tiling::TileCost goal = *cost == "span" ? tiling::TileCost::kSpanLength : tiling::TileCost::kArea;
    Mesh mesh;
    double total = 0, seconds = 0;
    long long examined = 0;
    int shared = -1;  // where the previous band's Q (this band's P) sits in the mesh
    std::vector<tiling::Point2> shared_points;
    int first_start = -1;
    tiling::Contour first, last;
    for (size_t s = 0; s + 1 < contours.size(); ++s) {
      tiling::Contour p = contours[s], q = contours[s + 1];
      try {
        tiling::normalize_contour(&p);
        tiling::normalize_contour(&q);
      } catch (const std::invalid_argument& e) {
        char where[96];
        std::snprintf(where, sizeof where, "contours at z=%g and z=%g: ", p.z, q.z);
        throw IoError((*files)[0], where + std::string(e.what()));
      }
      const auto t0 = std::chrono::steady_clock::now();
      tiling::Band band;
      if (*method == "filterbank" || *method == "wavelet") {
        tiling::MultiresOptions o;
        o.base = *base;
        o.cost = goal;
        o.threshold = *threshold;
        tiling::MultiresResult r =
            *method == "wavelet" ? tiling::single_wavelet_tiling(p, q, o) : tiling::filter_bank_tiling(p, q, o);
        band = r.band;
        examined += r.edges_examined;
        p = r.p;  // the band refers to the resampled contours
        q = r.q;
      } else if (*method == "fku") {
        band = tiling::optimal_tiling(p, q, goal);
      } else {
        band = tiling::greedy_tiling(p, q,
                                     *method == "greedy-cs" ? tiling::GreedyRule::kShorterDiagonal
                                                            : tiling::GreedyRule::kNormalizedArcLength,
                                     goal);
      }
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      total += band.cost;
      // The last band's Q is this band's P when both methods saw the same
      // points (rounding aside): share the vertices so the mesh is one piece.
      const auto close = [](const tiling::Point2& a, const tiling::Point2& b) {
        return std::fabs(a.x - b.x) <= 1e-9 * (1 + std::fabs(a.x)) && std::fabs(a.y - b.y) <= 1e-9 * (1 + std::fabs(a.y));
      };
      const bool same = shared >= 0 && shared_points.size() == p.points.size() &&
                        std::equal(p.points.begin(), p.points.end(), shared_points.begin(), close);
      const int p_start = same ? shared : static_cast<int>(mesh.vertices.size());
      shared = append_band(p, q, band, &mesh, same ? shared : -1);
      shared_points = q.points;
      if (s == 0) {
        first = p;
        first_start = p_start;
      }
      last = q;
    }
    // Bands of counter-clockwise contours face outward when z rises; the caps
    // follow the bands' winding (first down, last up) and a falling stack is
    // turned over at the end, so the surface always faces out.
    if (*caps) {
      append_cap(first, first_start, false, &mesh);
      append_cap(last, shared, true, &mesh);
    }
    if (last.z < first.z)
      for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
    write_mesh(*out, mesh);
    if (*stats)
      std::printf("{\"cost\": %.9g, \"seconds\": %.6f, \"vertices\": %zu, \"triangles\": %zu, \"edges_examined\": %lld}\n",
                  total, seconds, mesh.vertices.size(), mesh.triangles.size(), examined);
  });
}

}  // namespace lw::cli
