#include "io/slice_source.h"

#include <gtest/gtest.h>
#include <nifti2_io.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <random>

#include "common/io_error.h"
#include "tests/io/io_test_util.h"

namespace lw {
namespace {

std::vector<float> read_slice(const SliceSource& s, int z) {
  auto rows = s.open(z);
  const SliceInfo& i = s.info();
  std::vector<float> out, row(static_cast<size_t>(i.width) * i.channels.size());
  for (int y = 0; y < i.height; ++y) {
    rows->next(row.data());
    out.insert(out.end(), row.begin(), row.end());
  }
  return out;
}

TEST(SliceSource, NaturalOrder) {
  std::vector<std::string> v = {"s10.png", "s2.png", "s1.png", "s02b.png", "a.png"};
  std::sort(v.begin(), v.end(), natural_less);
  EXPECT_EQ(v, (std::vector<std::string>{"a.png", "s1.png", "s2.png", "s02b.png", "s10.png"}));
}

TEST(SliceSource, FolderGlobAndListInNaturalOrder) {
  const std::string dir = test::temp_dir("slices");
  for (int z : {10, 2, 1}) {
    Image img = test::noise_image(20, 12, {"Y"}, PixelType::kUInt16, z);
    img.planes[0] = static_cast<float>(z);  // marks the slice
    write_image(dir + "/slice" + std::to_string(z) + ".png", img, PixelType::kUInt16);
  }
  for (const std::vector<std::string>& in :
       {std::vector<std::string>{dir}, {dir + "/slice*.png"}, {dir + "/slice10.png", dir + "/slice1.png", dir + "/slice2.png"}}) {
    const auto s = open_slices(in);
    ASSERT_EQ(s->count(), 3);
    EXPECT_EQ(s->info().pixel_type, PixelType::kUInt16);
    EXPECT_EQ(read_slice(*s, 0)[0], 1.f);
    EXPECT_EQ(read_slice(*s, 1)[0], 2.f);
    EXPECT_EQ(read_slice(*s, 2)[0], 10.f);
  }
  // One slice of another size: the error names that file.
  write_image(dir + "/slice3.png", test::noise_image(21, 12, {"Y"}, PixelType::kUInt16, 3), PixelType::kUInt16);
  const auto s = open_slices({dir});
  try {
    read_slice(*s, 2);
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("slice3.png"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("first slice"), std::string::npos) << e.what();
  }
  EXPECT_THROW(open_slices({dir + "/nothing*.png"}), IoError);
}

TEST(SliceSource, MultiPageTiff) {
  const std::string dir = test::temp_dir("multipage");
  std::vector<Image> pages;
  for (int z = 0; z < 3; ++z) {
    pages.push_back(test::noise_image(16, 9, {"Y"}, PixelType::kUInt8, z));
    write_image(dir + "/p" + std::to_string(z) + ".tif", pages.back(), PixelType::kUInt8);
  }
  ASSERT_EQ(std::system(("oiiotool " + dir + "/p0.tif " + dir + "/p1.tif " + dir + "/p2.tif --siappendall -o " + dir +
                         "/stack.tif")
                            .c_str()),
            0);
  const auto s = open_slices({dir + "/stack.tif"});
  ASSERT_EQ(s->count(), 3);
  for (int z = 0; z < 3; ++z) EXPECT_EQ(read_slice(*s, z), pages[z].planes) << z;
}

TEST(SliceSource, NiftiKeepsValuesAndSpacing) {
  const std::string dir = test::temp_dir("nifti");
  const int64_t dims[] = {3, 7, 5, 4, 1, 1, 1, 1};
  nifti_image* nim = nifti_make_new_nim(dims, DT_INT16, 1);
  nim->dx = nim->pixdim[1] = 0.5f;
  nim->dy = nim->pixdim[2] = 0.5f;
  nim->dz = nim->pixdim[3] = 2.5f;
  int16_t* v = static_cast<int16_t*>(nim->data);
  for (int i = 0; i < 7 * 5 * 4; ++i) v[i] = static_cast<int16_t>(i * 97 - 1000);
  const std::string path = dir + "/vol.nii.gz";
  nifti_set_filenames(nim, path.c_str(), 0, 1);
  nifti_image_write(nim);
  nifti_image_free(nim);
  const auto s = open_slices({path});
  ASSERT_EQ(s->count(), 4);
  EXPECT_EQ(s->info().width, 7);
  EXPECT_EQ(s->info().pixel_type, PixelType::kInt16);
  EXPECT_FLOAT_EQ(s->spacing[2], 2.5f);
  EXPECT_EQ(read_slice(*s, 2)[3], static_cast<float>((2 * 35 + 3) * 97 - 1000));
}

// Issue 11 (fuzzing): a NIfTI header that declares far more voxels than
// its file holds is refused before libnifti allocates them.
TEST(SliceSource, NiftiDeclaringMoreThanItsFileHoldsIsRefused) {
  const std::string dir = test::temp_dir("nifti_huge");
  for (const char* name : {"/small.nii", "/small.nii.gz"}) {
    const int64_t dims[] = {3, 30000, 30000, 40, 1, 1, 1, 1};
    nifti_image* nim = nifti_make_new_nim(dims, DT_UINT8, 0);  // no data: only the header is written
    const std::string path = dir + name;
    nifti_set_filenames(nim, path.c_str(), 0, 1);
    nifti_image_write_hdr_img(nim, 0, "wb");
    nifti_image_free(nim);
    try {
      open_slices({path});
      ADD_FAILURE() << path << " opened";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("declares 30000x30000x40 voxels"), std::string::npos) << e.what();
    }
  }
}

TEST(SliceSource, RawVolumes) {
  const std::string dir = test::temp_dir("raw");
  const std::string path = dir + "/v.raw";
  {
    std::ofstream f(path, std::ios::binary);
    for (int i = 0; i < 4 * 3 * 2; ++i) {
      const unsigned char be[2] = {static_cast<unsigned char>(i >> 8), static_cast<unsigned char>(i * 11)};
      f.write(reinterpret_cast<const char*>(be), 2);
    }
  }
  const RawSpec spec = parse_raw_spec("4x3x2:uint16:be");
  const auto s = open_slices({path}, &spec);
  ASSERT_EQ(s->count(), 2);
  EXPECT_EQ(read_slice(*s, 1)[1], static_cast<float>(((13 >> 8) << 8) | ((13 * 11) & 255)));
  const RawSpec wrong = parse_raw_spec("5x3x2:uint16");
  EXPECT_THROW(open_slices({path}, &wrong), IoError);  // size does not match
  EXPECT_THROW(parse_raw_spec("4x3:uint16"), std::invalid_argument);
  EXPECT_THROW(parse_raw_spec("4x3x2:int64"), std::invalid_argument);
}

// RowReader::columns: a block of a distributed build reads columns
// x0..x1-1 of its rows (after a skip, too), the same samples as the whole
// rows hold there; raw files seek to them, tiled TIFFs decode their tiles,
// striped ones convert only them.
void expect_columns_match(const SliceSource& s, int z, std::mt19937& rng, const std::string& what) {
  const SliceInfo& info = s.info();
  const int C = static_cast<int>(info.channels.size()), W = info.width;
  const std::vector<float> all = read_slice(s, z);
  for (int round = 0; round < 6; ++round) {
    const int x0 = static_cast<int>(rng() % W), x1 = x0 + 1 + static_cast<int>(rng() % (W - x0));
    const int skip = static_cast<int>(rng() % info.height);
    auto rows = s.open(z);
    std::vector<float> row(static_cast<size_t>(W) * C);
    if (!rows->columns(x0, x1)) continue;  // this reader cannot: whole rows
    rows->skip(skip, row.data());
    for (int y = skip; y < std::min(info.height, skip + 40); ++y) {
      rows->next(row.data());
      for (int c = 0; c < C; ++c)
        for (int x = x0; x < x1; ++x)
          ASSERT_EQ(row[static_cast<size_t>(c) * (x1 - x0) + (x - x0)], all[(static_cast<size_t>(y) * C + c) * W + x])
              << what << ": columns " << x0 << "-" << x1 << " row " << y << " channel " << c;
    }
  }
}

TEST(SliceSource, ColumnsAreTheWholeRowsSamples) {
  const std::string dir = test::temp_dir("columns");
  std::mt19937 rng(20);
  {
    std::ofstream f(dir + "/v.raw", std::ios::binary);
    for (int i = 0; i < 300 * 70 * 2 * 2; ++i) f.put(static_cast<char>(rng()));
  }
  const RawSpec spec = parse_raw_spec("300x70x2:uint16:be");
  const auto raw = open_slices({dir + "/v.raw"}, &spec);
  ASSERT_TRUE(raw->open(1)->columns(3, 5));
  EXPECT_TRUE(raw->column_windows);
  expect_columns_match(*raw, 1, rng, "raw");
  {  // a NIfTI volume, held in memory
    const int64_t dims[] = {3, 150, 40, 3, 1, 1, 1, 1};
    nifti_image* nim = nifti_make_new_nim(dims, DT_UINT16, 1);
    uint16_t* v = static_cast<uint16_t*>(nim->data);
    for (int i = 0; i < 150 * 40 * 3; ++i) v[i] = static_cast<uint16_t>(rng());
    nifti_set_filenames(nim, (dir + "/v.nii").c_str(), 0, 1);
    nifti_image_write(nim);
    nifti_image_free(nim);
  }
  const auto nifti = open_slices({dir + "/v.nii"});
  ASSERT_TRUE(nifti->open(2)->columns(3, 5));
  EXPECT_TRUE(nifti->column_windows);
  expect_columns_match(*nifti, 2, rng, "NIfTI");
  write_image(dir + "/in.ppm", test::noise_image(300, 70, {"R", "G", "B"}, PixelType::kUInt8, 4), PixelType::kUInt8);
  // Whole rows whatever the window: a plan cuts such inputs in rows first.
  EXPECT_FALSE(open_slices({dir + "/in.ppm"})->column_windows);
  for (const std::string& layout : {std::string("-co TILED=YES -co BLOCKXSIZE=32 -co BLOCKYSIZE=16"), std::string()}) {
    const auto r = test::run_command("gdal_translate -q " + layout + " " + dir + "/in.ppm " + dir + "/in.tif");
    ASSERT_EQ(r.first, 0) << "gdal_translate (gdal-bin, tools/install_deps.sh) is needed: " << r.second;
    const auto tiff = open_slices({dir + "/in.tif"});
    ASSERT_TRUE(tiff->open(0)->columns(0, 1));
    EXPECT_EQ(tiff->column_windows, !layout.empty()) << "tiled files decode only a window's tiles";
    expect_columns_match(*tiff, 0, rng, layout.empty() ? "striped TIFF" : "tiled TIFF");
  }
}

}  // namespace
}  // namespace lw
