// GDAL datasets (VRT mosaics, COG, JPEG 2000, NetCDF/HDF subdatasets, any
// raster GDAL opens) read by windows, and Cloud Optimized GeoTIFFs written,
// behind a small interface so that only the commands that use GDAL load
// libgdal (~200 shared libraries in Debian's build). The implementation lives
// in the module liblenswave_gdal.so (io/gdal_backend.cpp), loaded on the first
// call to gdal_backend(), as liblenswave_oiio.so is (io/image_backend.h).
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/georef.h"
#include "common/image.h"

namespace lw {

struct GdalDatasetInfo {
  int width = 0, height = 0;
  std::vector<std::string> band_names;  // one per band: its description, else "B<n>" (1-based)
  PixelType pixel_type = PixelType::kFloat;  // of band 1; every band must share it
  std::string unsupported_type;  // GDAL's name of the sample type when it is none of PixelType's, else ""
  int block_width = 0, block_height = 0;  // band 1's natural block
  std::vector<std::string> subdatasets;  // names GDALOpen takes (NETCDF:"f.nc":var), for a container of them
};

// One open dataset. Not thread-safe (GDAL datasets are not).
class GdalDataset {
 public:
  virtual ~GdalDataset() = default;
  virtual const GdalDatasetInfo& info() const = 0;
  // Geotransform and CRS: valid when the dataset has a geotransform. The
  // CRS becomes the GeoTIFF keys GDAL writes for it (as gdal_translate to a
  // GeoTIFF would), so a store of a VRT and of its mosaicked GeoTIFF agree.
  virtual GeoReference georef() const = 0;
  // The window [x0, x0+w) x [y0, y0+h) of `bands` (1-based), as `type`
  // (uint8, uint16, int16, or float for half and float), band after band:
  // bands.size() planes of w x h samples. Throws IoError with GDAL's reason.
  virtual void read(int x0, int y0, int w, int h, const std::vector<int>& bands, PixelType type, void* out) = 0;
};

// A Cloud Optimized GeoTIFF being written: the full image and each overview
// are filled by rows, band by band, then finish() writes the COG.
struct CogSpec {
  int width = 0, height = 0;
  int bands = 1;
  PixelType type = PixelType::kUInt8;  // every level's sample type
  int overviews = 0;                  // overview k (1..) is ceil(width / 2^k) x ceil(height / 2^k)
  int tile_size = 256;
  std::string compression = "DEFLATE";  // the COG driver's COMPRESS
  const GeoReference* geo = nullptr;    // written when valid: the transform, and the CRS its keys describe
  std::string scratch;  // the intermediate tiled GeoTIFF's path (removed by finish and by the destructor)
};
class CogWriter {
 public:
  virtual ~CogWriter() = default;
  // Sizes of level `level` (0: the full image), as GDAL made it.
  virtual void level_size(int level, int* width, int* height) const = 0;
  // Rows [y0, y0 + rows) of band `band` (0-based) of level `level`, as the
  // spec's type (float for half and float), rows x width samples.
  virtual void write(int level, int band, int y0, int rows, const void* samples) = 0;
  // Writes the COG to `path` (a temporary the caller renames) with the
  // levels as its overviews, calling `progress` (if set) with the fraction
  // copied. Throws IoError.
  virtual void finish(const std::string& path, const std::function<void(double)>& progress) = 0;
};

class GdalBackend {
 public:
  virtual ~GdalBackend() = default;
  // Opens a dataset: a path or a name GDAL takes (NETCDF:"f.nc":var,
  // GTIFF_DIR:2:f.tif, /vsizip/...). Throws IoError with GDAL's reason.
  virtual std::unique_ptr<GdalDataset> open(const std::string& name) const = 0;
  // Starts a COG. Throws IoError naming spec.scratch.
  virtual std::unique_ptr<CogWriter> create_cog(const CogSpec& spec) const = 0;
  // "LAYOUT=COG" check: the IMAGE_STRUCTURE metadata item LAYOUT of `path`.
  virtual std::string layout(const std::string& path) const = 0;
};

// The GDAL backend, loaded on first use from (in order) the file named by
// $LENSWAVE_GDAL_MODULE, the executable's folder, ../lib/lenswave beside it,
// the folder of the shared library holding this code, and the build tree.
// Throws IoError naming liblenswave_gdal.so when it cannot be loaded.
const GdalBackend& gdal_backend();

}  // namespace lw

// The module's one exported symbol.
extern "C" const lw::GdalBackend* lenswave_gdal_backend();
