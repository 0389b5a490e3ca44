// Contours and meshes in and out, for the tiling module.
//
// Contour text: one "x y" per line; a blank line ends a contour; a line
// "z VALUE" gives the height of the contour it precedes (default: its index
// in the stack, below); '#' starts a comment. A file of bare "x y" lines is
// one closed contour. A point line is exactly two numbers.
// Contour JSON (*.json): {"contours": [{"z": 0, "points": [[x, y], ...]}, ...]}
// (or just the array; a contour may be a bare array of points).
#pragma once
#include <array>
#include <string>
#include <vector>

#include "tiling/contour.h"

namespace lw {

// A contour without a z gets first_index + its index in this file: its
// index in the whole stack when the caller passes how many contours earlier
// files held. Throws IoError: unreadable file, bad numbers or extra tokens
// (naming the line), NaN, contours under 3 points, self-intersecting contours.
std::vector<tiling::Contour> read_contours(const std::string& path, int first_index = 0);

// Throws IoError unless `path` ends in .txt or .json (what write_contours
// writes); call it before the work that makes the contours.
void check_contours_output(const std::string& path);

// Text (.txt) or JSON (.json), readable by read_contours; atomic. Throws
// IoError for any other extension.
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

// Throws IoError unless `path` ends in .obj, .ply or .stl.
void check_mesh_output(const std::string& path);

// .obj, .ply (ASCII) or .stl (binary) by extension; atomic. Throws IoError.
void write_mesh(const std::string& path, const Mesh& mesh);

}  // namespace lw
