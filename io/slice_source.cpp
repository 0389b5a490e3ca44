#include "io/slice_source.h"

#include <glob.h>
#include <nifti2_io.h>
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "io/gdal_slice_source.h"
#include "io/image_io.h"
#include "common/atomic_file.h"
#include "common/io_error.h"

namespace lw {

bool natural_less(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
      size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      size_t is = i, js = j;
      while (is + 1 < ie && a[is] == '0') ++is;
      while (js + 1 < je && b[js] == '0') ++js;
      const std::string na = a.substr(is, ie - is), nb = b.substr(js, je - js);
      if (na.size() != nb.size()) return na.size() < nb.size();
      if (na != nb) return na < nb;
      i = ie;
      j = je;
      continue;
    }
    if (a[i] != b[j]) return a[i] < b[j];
    ++i;
    ++j;
  }
  return a.size() - i < b.size() - j;
}

RawSpec parse_raw_spec(const std::string& spec) {
  RawSpec r;
  char type[16] = {0}, endian[8] = {0};
  const int n = std::sscanf(spec.c_str(), "%dx%dx%d:%15[a-z0-9]:%7[a-z]", &r.width, &r.height, &r.depth, type, endian);
  if (n < 4 || r.width <= 0 || r.height <= 0 || r.depth <= 0)
    throw std::invalid_argument("--raw wants WxHxD:uint8|uint16|float32[:le|be], got '" + spec + "'");
  const std::string t = type, e = endian;
  if (t == "uint8") r.type = PixelType::kUInt8;
  else if (t == "uint16") r.type = PixelType::kUInt16;
  else if (t == "float32") r.type = PixelType::kFloat;
  else throw std::invalid_argument("--raw sample type must be uint8, uint16 or float32, got '" + t + "'");
  if (n == 5 && e != "le" && e != "be") throw std::invalid_argument("--raw byte order must be le or be, got '" + e + "'");
  r.big_endian = e == "be";
  return r;
}

namespace {

// --- images through OpenImageIO (io/image_backend.h), a band of rows at a time ---

SliceInfo info_of(const ImageFileInfo& spec, const std::string& path) {
  SliceInfo s;
  s.width = spec.width;
  s.height = spec.height;
  s.channels = spec.channel_names;
  s.pixel_type = spec.pixel_type;
  if (spec.depth > 1) throw IoError(path, "3D (depth > 1) image files are not supported; give slices or NIfTI");
  return s;
}

std::string describe(const SliceInfo& s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height) + " with " + std::to_string(s.channels.size()) +
         " channel(s) of " + pixel_type_name(s.pixel_type);
}

void check_matches(const SliceInfo& got, const SliceInfo& want, const std::string& path, const std::string& first) {
  if (got.width != want.width || got.height != want.height || got.channels.size() != want.channels.size() ||
      got.pixel_type != want.pixel_type)
    throw IoError(path, "is " + describe(got) + ", but the first slice " + first + " is " + describe(want));
}

size_t sample_bytes(PixelType t) { return is_integer(t) ? pixel_type_bits(t) / 8 : sizeof(float); }

class ImageRows : public RowReader {
 public:
  ImageRows(const std::string& path, int subimage, const SliceInfo& want, const std::string& first) {
    in_ = open_image_file(path);
    if (subimage > 0) in_->seek(subimage);
    info_ = info_of(in_->info(), path);
    check_matches(info_, want, path, first);
    const ImageFileInfo& s = in_->info();
    band_rows_ = s.tile_height > 0 ? s.tile_height : 64;
    band_.resize(static_cast<size_t>(band_rows_) * s.width * info_.channels.size() * sample_bytes(info_.pixel_type));
    x1_ = band_x1_ = info_.width;
  }

  void next(float* planes) override {
    if (row_ >= band_y0_ + band_count_ || row_ < band_y0_) load_band();
    const int ch = static_cast<int>(info_.channels.size()), w = band_x1_ - band_x0_;
    const int x0 = x0_ - band_x0_, n = x1_ - x0_;  // the columns given, within the band read
    const size_t base = static_cast<size_t>(row_ - band_y0_) * w * ch;
    const auto put = [&](auto* src) {
      for (int c = 0; c < ch; ++c)
        for (int x = 0; x < n; ++x)
          planes[static_cast<size_t>(c) * n + x] = static_cast<float>(src[base + static_cast<size_t>(x0 + x) * ch + c]);
    };
    switch (info_.pixel_type) {
      case PixelType::kUInt8: put(reinterpret_cast<const uint8_t*>(band_.data())); break;
      case PixelType::kUInt16: put(reinterpret_cast<const uint16_t*>(band_.data())); break;
      case PixelType::kInt16: put(reinterpret_cast<const int16_t*>(band_.data())); break;
      default: put(reinterpret_cast<const float*>(band_.data())); break;
    }
    ++row_;
  }
  // Tiled and striped files decode only the bands asked for.
  void skip(int rows, float*) override { row_ += rows; }
  // Tiled files decode only the tiles of these columns; others convert only them.
  bool columns(int x0, int x1) override {
    x0_ = x0;
    x1_ = x1;
    const int tw = in_->info().tile_width;
    if (tw > 0) {
      band_x0_ = x0 / tw * tw;
      band_x1_ = std::min(info_.width, (x1 + tw - 1) / tw * tw);
    }
    band_count_ = 0;  // the next row loads its band anew
    return true;
  }

 private:
  void load_band() {
    band_y0_ = row_ / band_rows_ * band_rows_;  // whole tile rows (after a skip, too)
    band_count_ = std::min(band_rows_, info_.height - band_y0_);
    if (band_x0_ == 0 && band_x1_ == info_.width)
      in_->read_rows(band_y0_, band_y0_ + band_count_, info_.pixel_type, band_.data());
    else
      in_->read_tile_columns(band_y0_, band_y0_ + band_count_, band_x0_, band_x1_, info_.pixel_type, band_.data());
  }

  std::unique_ptr<ImageFileReader> in_;
  SliceInfo info_;
  int band_rows_ = 64, band_y0_ = 0, band_count_ = 0, row_ = 0;
  int x0_ = 0, x1_ = 0, band_x0_ = 0, band_x1_ = 0;  // columns given, and read (whole tiles)
  std::vector<unsigned char> band_;
};

SliceInfo probe(const std::string& path, int* subimages, GeoReference* geo, bool* tiled = nullptr) {
  auto in = open_image_file(path);
  const SliceInfo s = info_of(in->info(), path);
  *subimages = in->subimages();
  if (geo) *geo = in->georef();
  if (tiled) *tiled = in->info().tile_width > 0;  // decodes only a window's tiles (ImageRows::columns)
  // Fail fast on data that is not there: the first band of rows must decode
  // (a header that promises more than the file holds shows here, not after
  // the whole image has been streamed).
  // A tiled file decodes its first tile only: every task of a distributed
  // build probes its input, and a whole row of tiles is a 256th of a
  // 32768-row image per task.
  const ImageFileInfo& f = in->info();
  const int rows = std::min(f.height, f.tile_height > 0 ? f.tile_height : 1);
  const int cols = f.tile_width > 0 ? std::min(f.width, f.tile_width) : f.width;
  const size_t pixel = f.channel_names.size() * sample_bytes(s.pixel_type);
  std::vector<unsigned char> band(static_cast<size_t>(rows) * cols * pixel);
  if (cols < f.width && in->read_tile_columns(0, rows, 0, cols, s.pixel_type, band.data())) return s;
  band.resize(static_cast<size_t>(rows) * f.width * pixel);
  in->read_rows(0, rows, s.pixel_type, band.data());
  return s;
}

class FileListSource : public SliceSource {
 public:
  explicit FileListSource(std::vector<std::string> files) : files_(std::move(files)) {
    int pages;
    info_ = probe(files_[0], &pages, &geo, &column_windows);
  }
  // The first file already probed (open_slices of a single image).
  FileListSource(std::vector<std::string> files, const SliceInfo& info, const GeoReference& first_geo, bool tiled)
      : files_(std::move(files)), info_(info) {
    geo = first_geo;
    column_windows = tiled;
  }
  int count() const override { return static_cast<int>(files_.size()); }
  const SliceInfo& info() const override { return info_; }
  std::string name(int z) const override { return files_[z]; }
  std::unique_ptr<RowReader> open(int z) const override {
    return std::make_unique<ImageRows>(files_[z], 0, info_, files_[0]);
  }

 private:
  std::vector<std::string> files_;
  SliceInfo info_;
};

class MultiPageSource : public SliceSource {
 public:
  MultiPageSource(std::string path, int pages, SliceInfo info) : path_(std::move(path)), pages_(pages), info_(info) {}
  int count() const override { return pages_; }
  const SliceInfo& info() const override { return info_; }
  std::string name(int z) const override { return path_ + " page " + std::to_string(z); }
  std::unique_ptr<RowReader> open(int z) const override {
    return std::make_unique<ImageRows>(path_, z, info_, path_ + " page 0");
  }

 private:
  std::string path_;
  int pages_;
  SliceInfo info_;
};

// --- volumes held in memory row by row: NIfTI and raw ---

class MemoryRows : public RowReader {
 public:
  MemoryRows(const float* data, int width) : data_(data), width_(width), x1_(width) {}
  void next(float* planes) override {
    std::memcpy(planes, data_ + x0_, sizeof(float) * (x1_ - x0_));
    data_ += width_;
  }
  void skip(int rows, float*) override { data_ += static_cast<size_t>(rows) * width_; }
  bool columns(int x0, int x1) override {
    x0_ = x0;
    x1_ = x1;
    return true;
  }

 private:
  const float* data_;
  int width_, x0_ = 0, x1_;
};

class NiftiSource : public SliceSource {
 public:
  explicit NiftiSource(const std::string& path) : path_(path) {
    nifti_set_debug_level(0);
    // The header first: libnifti allocates whatever the header declares,
    // so the declared size is checked against the file before any data.
    nifti_image* nim = nifti_image_read(path.c_str(), 0);
    if (!nim) throw IoError(path, "cannot read NIfTI volume");
    const auto free_nim = [&] { nifti_image_free(nim); };
    const long long nx = nim->nx, ny = nim->ny, nz = std::max<int64_t>(1, nim->nz) * std::max<int64_t>(1, nim->nt);
    if (nx <= 0 || ny <= 0 || nx > (1 << 20) || ny > (1 << 20) || nz > (1 << 20) || nim->nbyper <= 0) {
      free_nim();
      throw IoError(path, "impossible NIfTI dimensions");
    }
    {
      const std::string data_file = nim->iname ? nim->iname : path;
      std::error_code ec;
      const long long have = static_cast<long long>(std::filesystem::file_size(data_file, ec));
      const long long need = nx * ny * nz * nim->nbyper;
      // gzip cannot compress by more than about 1032:1.
      const long long can_hold = nifti_is_gzfile(data_file.c_str()) ? have * 1032 : have - nim->iname_offset;
      if (!ec && need > can_hold) {
        free_nim();
        throw IoError(path, "declares " + std::to_string(nx) + "x" + std::to_string(ny) + "x" + std::to_string(nz) +
                                " voxels (" + std::to_string(need) + " bytes) but its data file holds only " +
                                std::to_string(have) + " bytes");
      }
    }
    if (nifti_image_load(nim) != 0 || !nim->data) {
      free_nim();
      throw IoError(path, "cannot read the NIfTI voxel data");
    }
    info_.width = static_cast<int>(nx);
    info_.height = static_cast<int>(ny);
    info_.channels = {"Y"};
    depth_ = static_cast<int>(nz);
    const size_t n = static_cast<size_t>(nx) * ny * nz;
    data_.resize(n);
    const auto copy = [&](auto* src) {
      for (size_t i = 0; i < n; ++i) data_[i] = static_cast<float>(src[i]);
    };
    switch (nim->datatype) {
      case DT_UINT8: info_.pixel_type = PixelType::kUInt8; copy(static_cast<uint8_t*>(nim->data)); break;
      case DT_UINT16: info_.pixel_type = PixelType::kUInt16; copy(static_cast<uint16_t*>(nim->data)); break;
      case DT_INT16: info_.pixel_type = PixelType::kInt16; copy(static_cast<int16_t*>(nim->data)); break;
      case DT_FLOAT32: info_.pixel_type = PixelType::kFloat; copy(static_cast<float*>(nim->data)); break;
      case DT_FLOAT64: info_.pixel_type = PixelType::kFloat; copy(static_cast<double*>(nim->data)); break;
      default: {
        const std::string t = nifti_datatype_string(nim->datatype);
        free_nim();
        throw IoError(path, "unsupported NIfTI data type " + t + " (uint8, uint16, int16, float32, float64)");
      }
    }
    column_windows = true;
    spacing = {static_cast<float>(nim->dx > 0 ? nim->dx : 1), static_cast<float>(nim->dy > 0 ? nim->dy : 1),
               static_cast<float>(nim->dz > 0 ? nim->dz : 1)};
    free_nim();
  }
  int count() const override { return depth_; }
  const SliceInfo& info() const override { return info_; }
  std::string name(int z) const override { return path_ + " slice " + std::to_string(z); }
  std::unique_ptr<RowReader> open(int z) const override {
    return std::make_unique<MemoryRows>(data_.data() + static_cast<size_t>(z) * info_.width * info_.height, info_.width);
  }

 private:
  std::string path_;
  SliceInfo info_;
  int depth_ = 0;
  std::vector<float> data_;
};

class RawRows : public RowReader {
 public:
  RawRows(const std::string& path, const RawSpec& spec, int z) : path_(path), spec_(spec) {
    f_ = std::fopen(path.c_str(), "rb");
    if (!f_) throw IoError(path, std::string("cannot open: ") + std::strerror(errno));
    bytes_ = spec.type == PixelType::kUInt8 ? 1 : spec.type == PixelType::kUInt16 ? 2 : 4;
    offset_ = static_cast<off_t>(z) * spec.width * spec.height * bytes_;
    if (fseeko(f_, offset_, SEEK_SET) != 0) throw IoError(path, "cannot seek to slice " + std::to_string(z));
    x1_ = spec.width;
    buf_.resize(static_cast<size_t>(spec.width) * bytes_);
  }
  ~RawRows() override {
    if (f_) std::fclose(f_);
  }
  void skip(int rows, float*) override {
    row_ += rows;
    if (fseeko(f_, static_cast<off_t>(rows) * spec_.width * bytes_, SEEK_CUR) != 0) throw IoError(path_, "cannot seek");
  }
  // A seek to the columns of each row.
  bool columns(int x0, int x1) override {
    x0_ = x0;
    x1_ = x1;
    return true;
  }
  void next(float* row) override {
    const int n = x1_ - x0_;
    const size_t bytes = static_cast<size_t>(n) * bytes_;
    if (n != spec_.width &&
        fseeko(f_, offset_ + (static_cast<off_t>(row_) * spec_.width + x0_) * bytes_, SEEK_SET) != 0)
      throw IoError(path_, "cannot seek");
    if (std::fread(buf_.data(), 1, bytes, f_) != bytes) throw IoError(path_, "file ends early");
    ++row_;
    const bool swap = spec_.big_endian;  // this machine is little-endian
    for (int x = 0; x < n; ++x) {
      unsigned char* p = buf_.data() + static_cast<size_t>(x) * bytes_;
      if (swap) std::reverse(p, p + bytes_);
      if (bytes_ == 1) row[x] = p[0];
      else if (bytes_ == 2) { uint16_t v; std::memcpy(&v, p, 2); row[x] = v; }
      else { float v; std::memcpy(&v, p, 4); row[x] = v; }
    }
  }

 private:
  std::string path_;
  RawSpec spec_;
  FILE* f_ = nullptr;
  int bytes_ = 1, row_ = 0, x0_ = 0, x1_ = 0;
  off_t offset_ = 0;
  std::vector<unsigned char> buf_;
};

class RawSource : public SliceSource {
 public:
  RawSource(const std::string& path, const RawSpec& spec) : path_(path), spec_(spec) {
    column_windows = true;
    info_.width = spec.width;
    info_.height = spec.height;
    info_.channels = {"Y"};
    info_.pixel_type = spec.type;
    const int bytes = spec.type == PixelType::kUInt8 ? 1 : spec.type == PixelType::kUInt16 ? 2 : 4;
    const long long want = static_cast<long long>(spec.width) * spec.height * spec.depth * bytes;
    struct stat st;
    if (stat(path.c_str(), &st) != 0) throw IoError(path, std::string("cannot open: ") + std::strerror(errno));
    if (st.st_size != want)
      throw IoError(path, "is " + std::to_string(st.st_size) + " bytes, but --raw " + std::to_string(spec.width) + "x" +
                              std::to_string(spec.height) + "x" + std::to_string(spec.depth) + " needs " +
                              std::to_string(want));
  }
  int count() const override { return spec_.depth; }
  const SliceInfo& info() const override { return info_; }
  std::string name(int z) const override { return path_ + " slice " + std::to_string(z); }
  std::unique_ptr<RowReader> open(int z) const override { return std::make_unique<RawRows>(path_, spec_, z); }

 private:
  std::string path_;
  RawSpec spec_;
  SliceInfo info_;
};

// --- choosing ---

std::set<std::string> image_extensions() {
  const std::vector<std::string> e = image_backend().extensions();
  return std::set<std::string>(e.begin(), e.end());
}

bool is_nifti(const std::string& p) {
  const auto ends = [&](const char* s) { return p.size() >= std::strlen(s) && p.compare(p.size() - std::strlen(s), std::strlen(s), s) == 0; };
  return ends(".nii") || ends(".nii.gz");
}

std::unique_ptr<SliceSource> from_files(std::vector<std::string> files, const std::vector<int>& bands) {
  std::sort(files.begin(), files.end(), natural_less);
  if (!bands.empty() || std::any_of(files.begin(), files.end(), is_gdal_input))
    return open_gdal_slices(files, bands);
  return std::make_unique<FileListSource>(std::move(files));
}

}  // namespace

std::unique_ptr<SliceSource> open_slices(const std::vector<std::string>& inputs, const RawSpec* raw,
                                         const std::vector<int>& bands) {
  if (inputs.empty()) throw IoError("(no input)", "give an image, a folder, a glob, a list, a multi-page TIFF or a NIfTI file");
  if (raw) {
    if (inputs.size() != 1) throw IoError(inputs[1], "--raw reads one file");
    if (!bands.empty()) throw IoError(inputs[0], "--band is for GDAL datasets, not --raw volumes");
    return std::make_unique<RawSource>(inputs[0], *raw);
  }
  if (inputs.size() > 1) return from_files(inputs, bands);
  const std::string& in = inputs[0];
  if (is_gdal_input(in)) return open_gdal_slices(inputs, bands);
  std::error_code ec;
  if (std::filesystem::is_directory(in, ec)) {
    const std::set<std::string> exts = image_extensions();
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(in, ec))
      // Of std::filesystem's extension: a dotfile such as ".png" has none, and is no image.
      if (e.is_regular_file() && exts.count(lower_extension(e.path().extension().string())))
        files.push_back(e.path().string());
    if (files.empty()) throw IoError(in, "no image files in this folder");
    return from_files(files, bands);
  }
  if (in.find_first_of("*?[") != std::string::npos) {
    glob_t g;
    std::vector<std::string> files;
    if (glob(in.c_str(), 0, nullptr, &g) == 0)
      for (size_t i = 0; i < g.gl_pathc; ++i) files.push_back(g.gl_pathv[i]);
    globfree(&g);
    if (files.empty()) throw IoError(in, "no files match this pattern");
    return from_files(files, bands);
  }
  if (!bands.empty()) return open_gdal_slices(inputs, bands);
  if (is_nifti(in)) return std::make_unique<NiftiSource>(in);
  int pages = 1;
  GeoReference geo;
  bool tiled = false;
  const SliceInfo info = probe(in, &pages, &geo, &tiled);
  if (pages > 1) {
    auto s = std::make_unique<MultiPageSource>(in, pages, info);
    s->geo = geo;
    s->column_windows = tiled;  // the first page's tiling
    return s;
  }
  return std::make_unique<FileListSource>(std::vector<std::string>{in}, info, geo, tiled);
}

std::vector<float> read_slice_channel(const SliceSource& source, int slice, int channel) {
  const SliceInfo& info = source.info();
  const int channels = static_cast<int>(info.channels.size());
  if (channel < 0 || channel >= channels) throw IoError(source.name(slice), "no channel " + std::to_string(channel));
  const size_t w = info.width;
  std::vector<float> plane(w * info.height), row(w * channels);
  auto rows = source.open(slice);
  for (int y = 0; y < info.height; ++y) {
    rows->next(row.data());
    std::copy(row.begin() + channel * w, row.begin() + (channel + 1) * w, plane.begin() + y * w);
  }
  return plane;
}

}  // namespace lw
