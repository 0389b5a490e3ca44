// GDAL datasets as slice sources (io/gdal_slice_source.h): a VRT mosaic of
// GeoTIFF tiles reads as the mosaicked GeoTIFF, with the VRT's
// georeferencing; JPEG 2000, NetCDF and GTIFF_DIR: names; --band choices;
// one-line reasons for what cannot be read. The datasets are made with
// gdal-bin, which CI installs (tools/install_deps.sh).
#include "io/gdal_slice_source.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include "common/io_error.h"
#include "tests/io/gdal_test_util.h"
#include "tests/io/io_test_util.h"

namespace lw {
namespace {

std::string dir() {
  static const std::string d = test::temp_dir("gdal_slices");
  return d;
}

std::vector<float> read_all(const SliceSource& s, int z = 0) {
  auto rows = s.open(z);
  const SliceInfo& i = s.info();
  std::vector<float> out, row(static_cast<size_t>(i.width) * i.channels.size());
  for (int y = 0; y < i.height; ++y) {
    rows->next(row.data());
    out.insert(out.end(), row.begin(), row.end());
  }
  return out;
}

// An RGB GeoTIFF of w x h (UTM 33N, 10 m pixels) and a VRT over four
// GeoTIFF tiles cut from it at (sx, sy).
struct Mosaic {
  std::string tif, vrt;
};
Mosaic make_mosaic(const std::string& name, int w, int h, int sx, int sy) {
  Mosaic m{dir() + "/" + name + ".tif", dir() + "/" + name + ".vrt"};
  const std::string png = dir() + "/" + name + ".png";
  write_image(png, test::noise_image(w, h, {"R", "G", "B"}, PixelType::kUInt8, 5), PixelType::kUInt8);
  test::run_ok("gdal_translate -q -of GTiff -a_srs EPSG:32633 -a_ullr 500000 4650000 " + std::to_string(500000 + 10 * w) + " " +
     std::to_string(4650000 - 10 * h) + " " + png + " " + m.tif);
  std::string tiles;
  int n = 0;
  for (const auto& [x, y, tw, th] : {std::array<int, 4>{0, 0, sx, sy}, {sx, 0, w - sx, sy}, {0, sy, sx, h - sy},
                                     {sx, sy, w - sx, h - sy}}) {
    const std::string t = dir() + "/" + name + "_tile" + std::to_string(n++) + ".tif";
    test::run_ok("gdal_translate -q -srcwin " + std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(tw) + " " +
       std::to_string(th) + " " + m.tif + " " + t);
    tiles += " " + t;
  }
  test::run_ok("gdalbuildvrt -q " + m.vrt + tiles);
  return m;
}

TEST(GdalSliceSource, WhichInputsGoToGdal) {
  for (const char* s : {"a.vrt", "x/Y.JP2", "f.nc", "f.h5", "NETCDF:\"f.nc\":var", "HDF5:\"f.h5\"://data",
                        "GTIFF_DIR:2:f.tif", "HDF4_SDS:x:f.hdf:0", "/vsizip/a.zip/b.tif"})
    EXPECT_TRUE(is_gdal_input(s)) << s;
  for (const char* s : {"a.tif", "a.png", "scan.nii.gz", "dir/slice_*.png", "C:", "ab:c.png", "Mixed:x.tif"})
    EXPECT_FALSE(is_gdal_input(s)) << s;
}

TEST(GdalSliceSource, BandLists) {
  EXPECT_EQ(parse_band_list("3,2,1"), (std::vector<int>{3, 2, 1}));
  EXPECT_EQ(parse_band_list("7"), (std::vector<int>{7}));
  for (const char* bad : {"", "0", "1,", ",1", "1,,2", "a", "2.5", "-1", "99999"})
    EXPECT_THROW(parse_band_list(bad), std::invalid_argument) << bad;
}

// The issue's test, at the source: the VRT reads as the mosaic, sample for
// sample, for uneven tile splits, with the VRT's (= the mosaic's) transform.
TEST(GdalSliceSource, VrtOfFourTilesReadsAsTheMosaic) {
  test::need_tool("gdal_translate");
  test::need_tool("gdalbuildvrt");
  for (const auto& [w, h, sx, sy] : {std::array<int, 4>{203, 150, 101, 70}, {64, 97, 13, 50}}) {
    const Mosaic m = make_mosaic("m" + std::to_string(w), w, h, sx, sy);
    const auto vrt = open_slices({m.vrt});
    const auto tif = open_slices({m.tif});  // OpenImageIO's reading
    ASSERT_EQ(vrt->count(), 1);
    EXPECT_EQ(vrt->info().width, w);
    EXPECT_EQ(vrt->info().height, h);
    EXPECT_EQ(vrt->info().channels, tif->info().channels);
    EXPECT_EQ(vrt->info().channels, (std::vector<std::string>{"R", "G", "B"}));
    EXPECT_EQ(vrt->info().pixel_type, PixelType::kUInt8);
    EXPECT_EQ(read_all(*vrt), read_all(*tif));
    ASSERT_TRUE(vrt->geo.valid);
    EXPECT_EQ(vrt->geo.transform, (std::array<double, 6>{500000, 10, 0, 4650000, 0, -10}));
    EXPECT_EQ(vrt->geo.transform, tif->geo.transform);
    EXPECT_EQ(crs_name(vrt->geo), "EPSG:32633 (WGS 84 / UTM zone 33N)");
  }
}

TEST(GdalSliceSource, BandsAreChosenAndOrdered) {
  test::need_tool("gdal_translate");
  test::need_tool("gdalbuildvrt");
  const Mosaic m = make_mosaic("bands", 40, 30, 20, 10);
  const auto all = open_slices({m.vrt});
  const auto two = open_slices({m.vrt}, nullptr, {3, 1});
  EXPECT_EQ(two->info().channels, (std::vector<std::string>{"B", "R"}));
  const std::vector<float> a = read_all(*all), b = read_all(*two);
  const size_t w = 40;
  for (size_t y = 0; y < 30; ++y)
    for (size_t x = 0; x < w; ++x) {
      ASSERT_EQ(b[y * 2 * w + x], a[y * 3 * w + 2 * w + x]);
      ASSERT_EQ(b[y * 2 * w + w + x], a[y * 3 * w + x]);
    }
  // --band sends a plain TIFF to GDAL too.
  EXPECT_EQ(open_slices({m.tif}, nullptr, {2})->info().channels, (std::vector<std::string>{"G"}));
  try {
    open_slices({m.vrt}, nullptr, {4});
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("bands.vrt"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no band 4"), std::string::npos) << e.what();
  }
}

TEST(GdalSliceSource, Jpeg2000NetcdfAndDirectoryNames) {
  test::need_tool("gdal_translate");
  test::need_tool("gdaladdo");
  const std::string png = dir() + "/one.png", tif = dir() + "/one.tif";
  write_image(png, test::noise_image(70, 45, {"Y"}, PixelType::kUInt16, 7), PixelType::kUInt16);
  test::run_ok("gdal_translate -q -of GTiff " + png + " " + tif);
  const std::vector<float> want = read_all(*open_slices({tif}));
  // Lossless JPEG 2000 (the reversible 5/3).
  test::run_ok("gdal_translate -q -of JP2OpenJPEG -co REVERSIBLE=YES -co QUALITY=100 " + tif + " " + dir() + "/one.jp2");
  EXPECT_EQ(read_all(*open_slices({dir() + "/one.jp2"})), want);
  // NetCDF, as a file and by its variable's name.
  test::run_ok("gdal_translate -q -of netCDF " + tif + " " + dir() + "/one.nc");
  EXPECT_EQ(read_all(*open_slices({dir() + "/one.nc"})), want);
  EXPECT_EQ(read_all(*open_slices({"NETCDF:\"" + dir() + "/one.nc\":Band1"})), want);
  // GTIFF_DIR:2: the first overview of a GeoTIFF.
  const std::string ov = dir() + "/ov.tif";
  test::run_ok("cp " + tif + " " + ov + " && gdaladdo -q -r nearest " + ov + " 2");
  const auto o = open_slices({"GTIFF_DIR:2:" + ov});
  EXPECT_EQ(o->info().width, 35);
  EXPECT_EQ(o->info().height, 23);
}

TEST(GdalSliceSource, UnreadableDatasetsAreOneReason) {
  test::need_tool("gdal_translate");
  test::need_tool("gdalbuildvrt");
  const auto reason = [](const std::vector<std::string>& in) -> std::string {
    try {
      read_all(*open_slices(in));
    } catch (const IoError& e) {
      return e.what();
    }
    return "";
  };
  std::string r = reason({dir() + "/none.vrt"});
  EXPECT_NE(r.find("none.vrt"), std::string::npos) << r;
  EXPECT_EQ(r.find('\n'), std::string::npos) << r;
  // A mosaic whose top-left tile is gone fails when opened, naming the VRT.
  const Mosaic m = make_mosaic("broken", 40, 30, 20, 10);
  std::filesystem::remove(dir() + "/broken_tile0.tif");
  r = reason({m.vrt});
  EXPECT_NE(r.find("broken.vrt"), std::string::npos) << r;
  EXPECT_EQ(r.find('\n'), std::string::npos) << r;
  // Int32 samples are not among Lenswave's types.
  test::run_ok("gdal_translate -q -ot Int32 " + m.tif + " " + dir() + "/int32.tif");
  r = reason({dir() + "/int32.tif"});  // OpenImageIO's refusal
  EXPECT_NE(r.find("int32.tif"), std::string::npos) << r;
  r = reason({"GTIFF_DIR:1:" + dir() + "/int32.tif"});
  EXPECT_NE(r.find("unsupported sample type Int32"), std::string::npos) << r;
}

}  // namespace
}  // namespace lw
