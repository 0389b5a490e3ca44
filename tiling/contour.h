// Closed planar contours on slices and the band of triangles that tiles two
// of them (Meyers section 1; Fuchs, Kedem and Uselton). A tiling between
// contours P (m vertices, height zp) and Q (n vertices, height zq) is a
// closed band: every triangle is one contour edge plus one vertex of the
// other contour, and every contour edge is used exactly once.
#pragma once
#include <array>
#include <vector>

namespace lw::tiling {

struct Point2 {
  double x = 0, y = 0;
};

struct Point3 {
  double x = 0, y = 0, z = 0;
};

struct Contour {
  std::vector<Point2> points;  // closed: the last point joins the first
  double z = 0;
};

// One triangle of a band: a span (p, q) advanced on P (p -> p+1) or on Q.
struct BandTriangle {
  int p = 0, q = 0;        // the span's vertices before the step (indices mod m, n)
  bool advance_p = false;  // true: (P_p, P_p+1, Q_q); false: (P_p, Q_q, Q_q+1)
};

struct Band {
  std::vector<BandTriangle> triangles;  // m + n of them, in order around the band
  double cost = 0;
};

enum class TileCost { kArea, kSpanLength };  // goal functions: total area, or total span length

// Signed area (counter-clockwise positive) and orientation fix-up.
double signed_area(const std::vector<Point2>& pts);
void make_counter_clockwise(Contour* c);

// The form every tiling method starts from, so that the result does not
// depend on how the contour was traced: consecutive duplicate points (and a
// closing point repeating the first) removed, counter-clockwise, starting at
// the lexicographically smallest (x, y). Throws std::invalid_argument when
// fewer than 3 distinct points remain.
void normalize_contour(Contour* c);

// Cost of one triangle of the band between p and q.
double triangle_cost(const Contour& p, const Contour& q, const BandTriangle& t, TileCost cost);

// The same for a triangle given by its span (a on P, b on Q) and third vertex c.
double triangle_cost(const Point3& a, const Point3& b, const Point3& c, bool advance_p, TileCost cost);

// True when `band` is a valid closed band between contours of m and n vertices.
bool is_valid_band(const Band& band, int m, int n);

}  // namespace lw::tiling
