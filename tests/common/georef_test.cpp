#include "common/georef.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "store/part_header.h"
#include "wavelet/balanced_scheme.h"
#include "wavelet/balanced_transform.h"
#include "wavelet/filter_set.h"

namespace lw {
namespace {

// The sampling level_sampling reports is the one the transform has: every
// table has sum(a) = 1 and is symmetric, so the coarse image of a ramp
// f(x, y) = x (level-0 sample centre x) holds, away from the borders, the
// level-0 position of each coarse sample's centre; likewise f(x, y) = y for
// the y direction (whose odd end alternates as x's does, but down the columns).
TEST(Georef, LevelSamplingIsWhereTheTransformPutsItsSamples) {
  const int L = 4;
  for (const bool along_y : {false, true}) {
    const int W = along_y ? 64 : 256, H = along_y ? 256 : 64;
    for (const FilterSet& f : filter_sets()) {
      PartHeader h;
      h.filter = f.name;
      h.levels = L;
      h.original_width = h.padded_width = W;
      h.original_height = h.padded_height = H;
      std::vector<float> plane(static_cast<size_t>(W) * H);
      for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) plane[static_cast<size_t>(y) * W + x] = static_cast<float>(along_y ? y : x);
      BalancedTransform2D<float> engine(BalancedScheme::of(f.name));
      engine.decompose(PlaneView<float>{plane.data(), W, W, H}, L);
      for (int k = L; k >= 1; --k) {
        SCOPED_TRACE(f.name + (along_y ? " y" : " x") + " level " + std::to_string(k));
        std::vector<float> work = plane;
        engine.reconstruct(PlaneView<float>{work.data(), W, W, H}, L, k);
        const LevelSampling s = level_sampling(h, k);
        EXPECT_EQ(along_y ? s.scale_y : s.scale_x, 1 << k);
        const int n = (along_y ? H : W) >> k;
        for (int i = n / 4; i < 3 * n / 4; ++i) {
          // Centre of sample i in level-0 pixel-corner coordinates, less 0.5
          // for the ramp's sample-centre values.
          const double centre = along_y ? s.offset_y + (i + 0.5) * s.scale_y - 0.5 : s.offset_x + (i + 0.5) * s.scale_x - 0.5;
          const size_t at = along_y ? static_cast<size_t>(i) * W + (W >> k) / 2 : static_cast<size_t>(H >> k) / 2 * W + i;
          EXPECT_NEAR(work[at], centre, 1e-3) << "i " << i;
        }
      }
    }
  }
}

TEST(Georef, LevelZeroAndWindowsMoveTheTransform) {
  GeoReference g;
  g.valid = true;
  g.transform = {500000, 10, 0, 4650000, 0, -10};
  const LevelSampling s{4, 4, -1.5, -1.5};
  const GeoReference w = level_window_georef(g, s, 3, 2);
  EXPECT_EQ(w.transform, (std::array<double, 6>{500000 + 10 * (-1.5 + 12), 40, 0, 4650000 - 10 * (-1.5 + 8), 0, -40}));
  const auto c = map_coordinates(g, s, 0.5, 0.5);  // centre of level-K sample (0, 0)
  EXPECT_DOUBLE_EQ(c[0], 500000 + 10 * 0.5);
  EXPECT_DOUBLE_EQ(c[1], 4650000 - 10 * 0.5);
  PartHeader h;
  h.filter = "haar";
  EXPECT_EQ(level_sampling(h, 0).scale_x, 1);
  EXPECT_EQ(level_sampling(h, 0).offset_x, 0);
}

TEST(Georef, TextFormRoundTripsAndRefusesJunk) {
  GeoReference g;
  g.valid = true;
  g.transform = {0.1, 1e-7, -2, 3.25, 0, -1.0 / 3};
  g.keys = {{1024, "GTModelTypeGeoKey", GeoKey::kShort, "1"},
            {1026, "GTCitationGeoKey", GeoKey::kAscii, "a;b\\c:d"},
            {2057, "GeogSemiMajorAxisGeoKey", GeoKey::kDouble, "6378137 298.257223563"}};
  const GeoReference b = parse_georef(format_georef(g));
  EXPECT_TRUE(b.valid);
  EXPECT_EQ(b.transform, g.transform);
  ASSERT_EQ(b.keys.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(b.keys[i].id, g.keys[i].id);
    EXPECT_EQ(b.keys[i].name, g.keys[i].name);
    EXPECT_EQ(b.keys[i].kind, g.keys[i].kind);
    EXPECT_EQ(b.keys[i].value, g.keys[i].value);
  }
  EXPECT_FALSE(parse_georef("").valid);
  EXPECT_EQ(format_georef(GeoReference{}), "");
  for (const char* bad : {"transform=1,2,3", "transform=1,2,3,4,5,x", "key=1:a:s:1", "transform=1,2,3,4,5,6;key=0:a:s:1",
                          "transform=1,2,3,4,5,6;key=5:a:q:1", "transform=1,2,3,4,5,6;what=1"})
    EXPECT_THROW(parse_georef(bad), std::invalid_argument) << bad;
}

TEST(Georef, CrsNameFromTheKeys) {
  GeoReference g;
  EXPECT_EQ(crs_name(g), "");
  g.keys = {{3072, "ProjectedCSTypeGeoKey", GeoKey::kShort, "32633"}};
  EXPECT_EQ(crs_name(g), "EPSG:32633");
  g.keys.push_back({2049, "GeogCitationGeoKey", GeoKey::kAscii, "WGS 84"});  // the datum: not the name
  g.keys.push_back({1026, "GTCitationGeoKey", GeoKey::kAscii, "WGS 84 / UTM zone 33N|"});
  EXPECT_EQ(crs_name(g), "EPSG:32633 (WGS 84 / UTM zone 33N)");
  g.keys[0].value = "32767";  // user defined: no code
  EXPECT_EQ(crs_name(g), "WGS 84 / UTM zone 33N");
  g.keys = {{2048, "GeographicTypeGeoKey", GeoKey::kShort, "4326"}, {2049, "GeogCitationGeoKey", GeoKey::kAscii, "WGS 84"}};
  EXPECT_EQ(crs_name(g), "EPSG:4326 (WGS 84)");
}

}  // namespace
}  // namespace lw
