// Contours and meshes in and out, for the tiling module.
//
// Contour text: one "x y" per line; a blank line ends a contour; a line
// "z VALUE" gives the height of the contour it precedes (default: its index);
// '#' starts a comment. A file of bare "x y" lines is one closed contour.
// Contour JSON (*.json): {"contours": [{"z": 0, "points": [[x, y], ...]}, ...]}
// (or just the array; a contour may be a bare array of points).
#pragma once
#include <array>
#include <string>
#include <vector>

#include "tiling/contour.h"

namespace lw {

// Throws IoError: unreadable file, bad numbers, NaN, contours under 3 points,
// self-intersecting contours.
std::vector<tiling::Contour> read_contours(const std::string& path);

// Text or JSON (by the .json extension), readable by read_contours; atomic.
void write_contours(const std::string& path, const std::vector<tiling::Contour>& contours);

struct Mesh {
  std::vector<std::array<double, 3>> vertices;
  std::vector<std::array<int, 3>> triangles;
};

// The band between contours as mesh triangles, appended to `mesh`. With
// p_first >= 0, P's vertices are already in the mesh from there (the last
// band's Q), so a stack shares its contours. Returns where Q's vertices start.
int append_band(const tiling::Contour& p, const tiling::Contour& q, const tiling::Band& band, Mesh* mesh,
                int p_first = -1);

// Closes the surface at contour `c`, whose vertices sit in the mesh from
// `first`: its polygon triangulated, facing up (+z) or down.
void append_cap(const tiling::Contour& c, int first, bool facing_up, Mesh* mesh);

// .obj, .ply (ASCII) or .stl (binary) by extension; atomic. Throws IoError.
void write_mesh(const std::string& path, const Mesh& mesh);

}  // namespace lw
