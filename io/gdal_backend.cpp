// The GDAL backend (io/gdal_io.h), built as liblenswave_gdal.so: every GDAL
// call of Lenswave is here. Datasets are read with RasterIO by windows, so a
// VRT mosaic opens only the tiles a window touches; COGs are written as a
// tiled GeoTIFF with empty overviews that the caller fills with the store's
// own levels, then copied by GDAL's COG driver, which lays them out as the
// COG specification wants (overviews first, tiles in order).
#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_string.h>
#include <unistd.h>

#include <cstdlib>

#include <algorithm>
#include <cmath>
#include <mutex>

#include "common/io_error.h"
#include "io/gdal_io.h"
#include "io/geotiff_tags.h"

namespace lw {
namespace {

void init_gdal() {
  static std::once_flag once;
  std::call_once(once, [] {
    // GDAL's block cache defaults to 5% of RAM; the exports stream and
    // promise bounded memory, so keep it small unless the user says otherwise.
    if (!CPLGetConfigOption("GDAL_CACHEMAX", nullptr)) CPLSetConfigOption("GDAL_CACHEMAX", "32");
    // Errors come back as exceptions with CPLGetLastErrorMsg(); warnings
    // (a VRT source's missing statistics, say) are not printed.
    CPLSetErrorHandler(CPLQuietErrorHandler);
    GDALAllRegister();
  });
}

std::string last_error(const char* fallback) {
  const char* m = CPLGetLastErrorMsg();
  std::string s = m && *m ? m : fallback;
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

GDALDataType gdal_type(PixelType t) {
  switch (t) {
    case PixelType::kUInt8: return GDT_Byte;
    case PixelType::kUInt16: return GDT_UInt16;
    case PixelType::kInt16: return GDT_Int16;
    default: return GDT_Float32;
  }
}

size_t sample_bytes(PixelType t) { return static_cast<size_t>(GDALGetDataTypeSizeBytes(gdal_type(t))); }

std::string band_name(GDALRasterBand* b, int n) {
  switch (b->GetColorInterpretation()) {
    case GCI_RedBand: return "R";
    case GCI_GreenBand: return "G";
    case GCI_BlueBand: return "B";
    case GCI_AlphaBand: return "A";
    case GCI_GrayIndex: return "Y";
    default: break;
  }
  const char* d = b->GetDescription();
  return d && *d ? d : "B" + std::to_string(n);
}

// A scratch TIFF of one pixel in $TMPDIR, removed when done: GeoKeys are
// translated to and from a CRS by GDAL's own GeoTIFF code (libgeotiff)
// through it, so a dataset's CRS becomes exactly the keys gdal_translate
// would write, and a store's keys exactly the CRS GDAL reads from them.
class ScratchTiff {
 public:
  ScratchTiff() {
    const char* tmp = std::getenv("TMPDIR");
    path_ = std::string(tmp && *tmp ? tmp : "/tmp") + "/lenswave-geokeys-XXXXXX.tif";
    const int fd = mkstemps(path_.data(), 4);
    if (fd < 0) {
      path_.clear();
      return;
    }
    ::close(fd);
  }
  ~ScratchTiff() {
    if (!path_.empty()) ::unlink(path_.c_str());
  }
  // A 1x1 GeoTIFF, georeferenced by `t` and `srs` when given.
  bool create(const double* t, const OGRSpatialReference* srs) const {
    GDALDriver* gtiff = GetGDALDriverManager()->GetDriverByName("GTiff");
    if (path_.empty() || !gtiff) return false;
    GDALDataset* ds = gtiff->Create(path_.c_str(), 1, 1, 1, GDT_Byte, nullptr);
    if (!ds) return false;
    if (t) ds->SetGeoTransform(const_cast<double*>(t));
    if (srs) ds->SetSpatialRef(srs);
    GDALClose(ds);
    return true;
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::vector<GeoKey> keys_of(const OGRSpatialReference& srs, const double* t) {
  const ScratchTiff tiff;
  if (!tiff.create(t, &srs)) return {};
  return read_geotiff_tags(tiff.path()).keys;
}

// The CRS the keys describe; empty when they describe none.
OGRSpatialReference crs_of(const GeoReference& g) {
  OGRSpatialReference srs;
  if (g.keys.empty()) return srs;
  const ScratchTiff tiff;
  if (!tiff.create(nullptr, nullptr)) return srs;
  try {
    write_geotiff_tags(tiff.path(), tiff.path(), g);
  } catch (const IoError&) {
    return srs;  // keys libtiff cannot write: the COG gets the transform only
  }
  GDALDataset* ds = GDALDataset::Open(tiff.path().c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY);
  if (!ds) return srs;
  if (const OGRSpatialReference* s = ds->GetSpatialRef()) srs = *s;
  GDALClose(ds);
  return srs;
}

class Dataset : public GdalDataset {
 public:
  explicit Dataset(const std::string& name) : name_(name) {
    CPLErrorReset();
    ds_ = GDALDataset::Open(name.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY);
    if (!ds_) {
      VSIStatBufL st;
      if (name.find(':') == std::string::npos && VSIStatL(name.c_str(), &st) != 0) throw IoError(name, "no such file");
      throw IoError(name, "GDAL cannot open it: " + last_error("not a raster GDAL reads"));
    }
    info_.width = ds_->GetRasterXSize();
    info_.height = ds_->GetRasterYSize();
    if (char** sub = ds_->GetMetadata("SUBDATASETS"))
      for (char** p = sub; *p; ++p) {
        const std::string item = *p;
        const size_t eq = item.find('=');
        if (eq != std::string::npos && eq >= 5 && item.compare(eq - 5, 5, "_NAME") == 0) info_.subdatasets.push_back(item.substr(eq + 1));
      }
    const int bands = ds_->GetRasterCount();
    for (int b = 1; b <= bands; ++b) info_.band_names.push_back(band_name(ds_->GetRasterBand(b), b));
    if (bands > 0) {
      GDALRasterBand* first = ds_->GetRasterBand(1);
      first->GetBlockSize(&info_.block_width, &info_.block_height);
      const GDALDataType t = first->GetRasterDataType();
      switch (t) {
        case GDT_Byte: info_.pixel_type = PixelType::kUInt8; break;
        case GDT_UInt16: info_.pixel_type = PixelType::kUInt16; break;
        case GDT_Int16: info_.pixel_type = PixelType::kInt16; break;
        case GDT_Float32: case GDT_Float64: info_.pixel_type = PixelType::kFloat; break;
        default: info_.unsupported_type = GDALGetDataTypeName(t); break;
      }
      for (int b = 2; b <= bands && info_.unsupported_type.empty(); ++b)
        if (ds_->GetRasterBand(b)->GetRasterDataType() != t)
          info_.unsupported_type = std::string("bands of different types (band 1 ") + GDALGetDataTypeName(t) + ", band " +
                                   std::to_string(b) + " " +
                                   GDALGetDataTypeName(ds_->GetRasterBand(b)->GetRasterDataType()) + ")";
    }
  }
  ~Dataset() override { GDALClose(ds_); }
  const GdalDatasetInfo& info() const override { return info_; }

  GeoReference georef() const override {
    GeoReference g;
    double t[6];
    if (ds_->GetGeoTransform(t) != CE_None) return g;
    g.valid = true;
    std::copy(t, t + 6, g.transform.begin());
    if (const OGRSpatialReference* srs = ds_->GetSpatialRef()) g.keys = keys_of(*srs, t);
    return g;
  }

  void read(int x0, int y0, int w, int h, const std::vector<int>& bands, PixelType type, void* out) override {
    const size_t bytes = sample_bytes(type);
    std::vector<int> list(bands);
    CPLErrorReset();
    const CPLErr e = ds_->RasterIO(GF_Read, x0, y0, w, h, out, w, h, gdal_type(type), static_cast<int>(list.size()),
                                   list.data(), static_cast<GSpacing>(bytes), static_cast<GSpacing>(bytes) * w,
                                   static_cast<GSpacing>(bytes) * w * h, nullptr);
    if (e != CE_None)
      throw IoError(name_, "GDAL cannot read rows " + std::to_string(y0) + ".." + std::to_string(y0 + h - 1) + ": " +
                               last_error("read error"));
  }

 private:
  std::string name_;
  GDALDataset* ds_ = nullptr;
  GdalDatasetInfo info_;
};

class Cog : public CogWriter {
 public:
  explicit Cog(const CogSpec& spec) : spec_(spec) {
    init_gdal();
    GDALDriver* gtiff = GetGDALDriverManager()->GetDriverByName("GTiff");
    if (!gtiff) throw IoError(spec.scratch, "GDAL has no GTiff driver");
    const std::string ts = std::to_string(spec.tile_size);
    // The scratch copy: tiled, one band after another (each band's rows are
    // written once, top to bottom, so every block is whole when flushed),
    // compressed fast; the COG driver re-codes it as asked.
    CPLStringList opts;
    opts.SetNameValue("TILED", "YES");
    opts.SetNameValue("BLOCKXSIZE", ts.c_str());
    opts.SetNameValue("BLOCKYSIZE", ts.c_str());
    opts.SetNameValue("INTERLEAVE", "BAND");
    opts.SetNameValue("COMPRESS", "ZSTD");
    opts.SetNameValue("ZSTD_LEVEL", "1");
    opts.SetNameValue("BIGTIFF", "IF_SAFER");
    CPLErrorReset();
    ds_ = gtiff->Create(spec.scratch.c_str(), spec.width, spec.height, spec.bands, gdal_type(spec.type), opts.List());
    if (!ds_) throw IoError(spec.scratch, "GDAL cannot create it: " + last_error("create failed"));
    if (spec.geo && spec.geo->valid) {
      double t[6];
      std::copy(spec.geo->transform.begin(), spec.geo->transform.end(), t);
      ds_->SetGeoTransform(t);
      const OGRSpatialReference srs = crs_of(*spec.geo);
      if (!srs.IsEmpty()) ds_->SetSpatialRef(&srs);
    }
    if (spec.overviews > 0) {
      std::vector<int> factors;
      for (int k = 1; k <= spec.overviews; ++k) factors.push_back(1 << k);
      // "NONE": the overview bands are created empty; write() fills them
      // with the store's own levels, not GDAL's resampling.
      CPLErrorReset();
      if (ds_->BuildOverviews("NONE", spec.overviews, factors.data(), 0, nullptr, nullptr, nullptr, nullptr) != CE_None)
        throw IoError(spec.scratch, "GDAL cannot create the overviews: " + last_error("BuildOverviews failed"));
    }
  }
  ~Cog() override {
    if (ds_) GDALClose(ds_);
    ::unlink(spec_.scratch.c_str());
  }

  void level_size(int level, int* width, int* height) const override {
    GDALRasterBand* b = band(level, 0);
    *width = b->GetXSize();
    *height = b->GetYSize();
  }

  void write(int level, int band_index, int y0, int rows, const void* samples) override {
    GDALRasterBand* b = band(level, band_index);
    CPLErrorReset();
    if (b->RasterIO(GF_Write, 0, y0, b->GetXSize(), rows, const_cast<void*>(samples), b->GetXSize(), rows,
                    gdal_type(spec_.type), 0, 0, nullptr) != CE_None)
      throw IoError(spec_.scratch, "GDAL cannot write level " + std::to_string(level) + ": " + last_error("write failed"));
  }

  void finish(const std::string& path, const std::function<void(double)>& progress) override {
    CPLErrorReset();
    ds_->FlushCache();  // void before GDAL 3.7: errors are in CPLGetLastErrorType
    if (CPLGetLastErrorType() == CE_Failure || CPLGetLastErrorType() == CE_Fatal)
      throw IoError(spec_.scratch, "GDAL cannot write it: " + last_error("flush failed"));
    GDALDriver* cog = GetGDALDriverManager()->GetDriverByName("COG");
    if (!cog) throw IoError(path, "GDAL has no COG driver (GDAL 3.1 or later)");
    CPLStringList opts;
    opts.SetNameValue("COMPRESS", spec_.compression.c_str());
    opts.SetNameValue("BLOCKSIZE", std::to_string(spec_.tile_size).c_str());
    opts.SetNameValue("OVERVIEWS", spec_.overviews > 0 ? "FORCE_USE_EXISTING" : "NONE");
    opts.SetNameValue("BIGTIFF", "IF_SAFER");
    opts.SetNameValue("NUM_THREADS", "ALL_CPUS");
    const auto tick = [](double done, const char*, void* data) -> int {
      const auto* f = static_cast<const std::function<void(double)>*>(data);
      if (*f) (*f)(done);
      return TRUE;
    };
    GDALDataset* out = cog->CreateCopy(path.c_str(), ds_, FALSE, opts.List(), tick, const_cast<std::function<void(double)>*>(&progress));
    if (!out) throw IoError(path, "GDAL's COG driver failed: " + last_error("CreateCopy failed"));
    CPLErrorReset();
    GDALClose(out);  // void before GDAL 3.8
    if (CPLGetLastErrorType() == CE_Failure || CPLGetLastErrorType() == CE_Fatal)
      throw IoError(path, "GDAL cannot finish it: " + last_error("close failed"));
    GDALClose(ds_);
    ds_ = nullptr;
    ::unlink(spec_.scratch.c_str());
  }

 private:
  GDALRasterBand* band(int level, int b) const {
    GDALRasterBand* base = ds_->GetRasterBand(b + 1);
    if (level == 0) return base;
    GDALRasterBand* ov = base->GetOverview(level - 1);
    if (!ov) throw IoError(spec_.scratch, "GDAL made no overview " + std::to_string(level));
    return ov;
  }

  CogSpec spec_;
  GDALDataset* ds_ = nullptr;
};

class Backend : public GdalBackend {
 public:
  std::unique_ptr<GdalDataset> open(const std::string& name) const override {
    init_gdal();
    return std::make_unique<Dataset>(name);
  }
  std::unique_ptr<CogWriter> create_cog(const CogSpec& spec) const override { return std::make_unique<Cog>(spec); }
  std::string layout(const std::string& path) const override {
    init_gdal();
    GDALDataset* ds = GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY);
    if (!ds) throw IoError(path, "GDAL cannot open it: " + last_error("not a raster GDAL reads"));
    const char* l = ds->GetMetadataItem("LAYOUT", "IMAGE_STRUCTURE");
    const std::string out = l ? l : "";
    GDALClose(ds);
    return out;
  }
};

}  // namespace
}  // namespace lw

extern "C" __attribute__((visibility("default"))) const lw::GdalBackend* lenswave_gdal_backend() {
  static const lw::Backend backend;
  return &backend;
}
