// Curves in and out for the multiresolution-curves module: SVG (a <path>
// with M/L/H/V/C/Z commands, absolute or relative, or a <polyline>) and
// plain "x y" text; out, SVG as one cubic Bezier path (exact for cubic
// B-splines) or text samples.
#pragma once
#include <string>
#include <vector>

#include "curves/multires_curve.h"

namespace lw {

// The first path, polyline or polygon of an SVG file (Bezier segments
// sampled densely), or the points of a text file. `closed` (if given) says
// whether it is a closed outline: a path with Z, a polygon, or points whose
// last repeats the first (dropped). A path is one subpath (one M, Z only at
// the end). Throws IoError: unreadable, no path, a second subpath,
// unsupported command (Q, S, T, A), NaN, a text line that is not exactly
// "x y", fewer than 2 points.
std::vector<curves::Point> read_curve(const std::string& path, bool* closed = nullptr);

// Throws IoError unless `path` ends in .svg or .txt (what the writers
// write); call it before the work that makes the curve.
void check_curve_output(const std::string& path);

// A closed outline (a polygon) as SVG (a path ending in Z) or text (the
// first point repeated at the end), by extension. Atomic. Throws IoError.
void write_closed_curve(const std::string& path, const std::vector<curves::Point>& vertices);

// The curve (control points at level j) as SVG (.svg: a cubic Bezier path
// for degree 3, a dense polyline path otherwise) or text (.txt: 1000 samples).
// Atomic. Throws IoError.
void write_curve(const std::string& path, int degree, int j, const std::vector<curves::Point>& control);

}  // namespace lw
