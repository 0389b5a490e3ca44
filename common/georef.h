// Georeferencing of an image (GeoTIFF): where its samples lie on a map, and
// where the samples of a coarser level or of a window lie.
#pragma once
#include <array>
#include <string>
#include <vector>

namespace lw {

// One GeoTIFF key (GeoKeyDirectory entry): id, name, and value as text
// (a number, several numbers separated by spaces, or a string).
struct GeoKey {
  int id = 0;
  std::string name;  // e.g. "ProjectedCSTypeGeoKey", "GeoKey4099" for ids without a name here
  enum Kind { kShort, kDouble, kAscii } kind = kShort;
  std::string value;  // "32633", "6378137 298.257", "WGS 84 / UTM zone 33N"
};

struct GeoReference {
  bool valid = false;
  // GDAL's geotransform: map X = t[0] + col*t[1] + row*t[2], map Y = t[3] +
  // col*t[4] + row*t[5], where (col, row) = (0, 0) is the top-left corner of
  // the top-left pixel and (0.5, 0.5) its centre (GeoTIFF PixelIsArea).
  std::array<double, 6> transform = {0, 1, 0, 0, 0, 1};
  std::vector<GeoKey> keys;  // the CRS, as the file's GeoKeyDirectory gives it
};

// Where the samples of one level lie on the level-0 pixel grid (corner
// convention as above): the top-left corner of level-K sample (i, j) is at
// level-0 pixel coordinates (offset_x + i*scale_x, offset_y + j*scale_y).
struct LevelSampling {
  double scale_x = 1, scale_y = 1, offset_x = 0, offset_y = 0;
};


// Map coordinates of the point (x, y), in level-K samples with the corner
// convention ((0.5, 0.5) is the centre of sample (0, 0)), for a level
// sampled as `s` of an image georeferenced by `g`. The viewer's readout:
// map_coordinates(g, level_sampling(h, K), x, y).
std::array<double, 2> map_coordinates(const GeoReference& g, const LevelSampling& s, double x, double y);

// The georeferencing of a level sampled as `s`, cropped to the window whose
// top-left sample of that level is (x0, y0).
GeoReference level_window_georef(const GeoReference& g, const LevelSampling& s, long long x0 = 0, long long y0 = 0);

// The CRS as a person reads it: "EPSG:32633 (WGS 84 / UTM zone 33N)" from
// the projected or geographic CRS code key (3072, 2048; 32767 is "user
// defined", not a code) and the citation keys (projected: 3073, 1026,
// 2049; geographic: 2049, 1026); "" when the keys say neither.
std::string crs_name(const GeoReference& g);

// Text form kept in a store's header and shown by `info`:
// "transform=t0,t1,t2,t3,t4,t5;key=ID:NAME:KIND:VALUE;..." (KIND s/d/a;
// ';' and '\' in values escaped with '\'). parse_georef throws
// std::invalid_argument on text it cannot read.
std::string format_georef(const GeoReference& g);
GeoReference parse_georef(const std::string& text);

}  // namespace lw
