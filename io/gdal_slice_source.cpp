#include "io/gdal_slice_source.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <stdexcept>

#include "common/atomic_file.h"
#include "common/io_error.h"
#include "io/gdal_io.h"

namespace lw {

bool is_gdal_input(const std::string& input) {
  if (input.rfind("/vsi", 0) == 0) return true;
  // A driver prefix: capitals, digits and '_' before the first ':'
  // (NETCDF:, HDF5:, HDF4_SDS:, GTIFF_DIR:), never a path's first component.
  const size_t colon = input.find(':');
  if (colon != std::string::npos && colon >= 3) {
    bool prefix = std::isupper(static_cast<unsigned char>(input[0])) != 0;
    for (size_t i = 0; i < colon && prefix; ++i) {
      const unsigned char c = static_cast<unsigned char>(input[i]);
      prefix = std::isupper(c) || std::isdigit(c) || c == '_';
    }
    if (prefix) return true;
  }
  static const char* const kExtensions[] = {"vrt", "jp2", "j2k", "jpx", "nc", "nc4", "h5", "hdf", "hdf5", "he5", "hdf4"};
  const std::string ext = lower_extension(input);
  return std::any_of(std::begin(kExtensions), std::end(kExtensions), [&](const char* e) { return ext == e; });
}

std::vector<int> parse_band_list(const std::string& text) {
  std::vector<int> bands;
  size_t at = 0;
  while (at <= text.size()) {
    const size_t comma = std::min(text.find(',', at), text.size());
    const std::string item = text.substr(at, comma - at);
    char* end = nullptr;
    const long v = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end || v < 1 || v > 65535)
      throw std::invalid_argument("--band wants band numbers from 1, separated by commas (3,2,1), got '" + text + "'");
    bands.push_back(static_cast<int>(v));
    at = comma + 1;
  }
  return bands;
}

namespace {

size_t sample_bytes(PixelType t) { return is_integer(t) ? pixel_type_bits(t) / 8 : sizeof(float); }

std::string describe(const SliceInfo& s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height) + " with " + std::to_string(s.channels.size()) +
         " band(s) of " + pixel_type_name(s.pixel_type);
}

// Opens `name` and checks what Lenswave needs of it; fills `info` with the
// chosen bands.
std::unique_ptr<GdalDataset> open_checked(const std::string& name, const std::vector<int>& bands, SliceInfo* info,
                                          std::vector<int>* chosen) {
  auto ds = gdal_backend().open(name);
  const GdalDatasetInfo& d = ds->info();
  if (d.band_names.empty()) {
    if (!d.subdatasets.empty()) {
      std::string list;
      for (size_t i = 0; i < d.subdatasets.size() && i < 8; ++i) list += (i ? ", " : "") + d.subdatasets[i];
      if (d.subdatasets.size() > 8) list += ", ...";
      throw IoError(name, "holds " + std::to_string(d.subdatasets.size()) +
                              " subdatasets, not one image; give one by name: " + list);
    }
    throw IoError(name, "has no raster bands");
  }
  if (!d.unsupported_type.empty())
    throw IoError(name, "unsupported sample type " + d.unsupported_type + " (Byte, UInt16, Int16, Float32, Float64)");
  if (d.width <= 0 || d.height <= 0) throw IoError(name, "is empty (0 pixels)");
  const int count = static_cast<int>(d.band_names.size());
  chosen->clear();
  if (bands.empty())
    for (int b = 1; b <= count; ++b) chosen->push_back(b);
  for (int b : bands) {
    if (b > count) throw IoError(name, "has no band " + std::to_string(b) + " (--band counts from 1 to " + std::to_string(count) + ")");
    chosen->push_back(b);
  }
  info->width = d.width;
  info->height = d.height;
  info->pixel_type = d.pixel_type;
  info->channels.clear();
  for (int b : *chosen) info->channels.push_back(d.band_names[b - 1]);
  return ds;
}

// Rows of one dataset, read a band of rows at a time (a multiple of the
// dataset's block height, so each block is decoded once).
class GdalRows : public RowReader {
 public:
  GdalRows(const std::string& name, const std::vector<int>& bands, const SliceInfo& want, const std::string& first)
      : name_(name) {
    SliceInfo got;
    ds_ = open_checked(name, bands, &got, &bands_);
    if (got.width != want.width || got.height != want.height || got.channels.size() != want.channels.size() ||
        got.pixel_type != want.pixel_type)
      throw IoError(name, "is " + describe(got) + ", but the first slice " + first + " is " + describe(want));
    info_ = got;
    const int block = ds_->info().block_height;
    band_rows_ = block > 0 && block <= 1024 ? std::max(block, 64 / block * block) : 64;
    band_.resize(static_cast<size_t>(band_rows_) * info_.width * bands_.size() * sample_bytes(info_.pixel_type));
  }

  void next(float* planes) override {
    if (row_ >= band_y0_ + band_count_) load_band();
    const size_t w = info_.width, plane = w * band_count_;
    const size_t base = static_cast<size_t>(row_ - band_y0_) * w;
    const auto put = [&](auto* src) {
      for (size_t c = 0; c < bands_.size(); ++c)
        for (size_t x = 0; x < w; ++x) planes[c * w + x] = static_cast<float>(src[c * plane + base + x]);
    };
    switch (info_.pixel_type) {
      case PixelType::kUInt8: put(reinterpret_cast<const uint8_t*>(band_.data())); break;
      case PixelType::kUInt16: put(reinterpret_cast<const uint16_t*>(band_.data())); break;
      case PixelType::kInt16: put(reinterpret_cast<const int16_t*>(band_.data())); break;
      default: put(reinterpret_cast<const float*>(band_.data())); break;
    }
    ++row_;
  }

 private:
  void load_band() {
    if (row_ >= info_.height) throw IoError(name_, "read past the last row");
    band_y0_ = row_;
    band_count_ = std::min(band_rows_, info_.height - row_);
    ds_->read(0, band_y0_, info_.width, band_count_, bands_, info_.pixel_type, band_.data());
  }

  std::string name_;
  std::unique_ptr<GdalDataset> ds_;
  std::vector<int> bands_;
  SliceInfo info_;
  int band_rows_ = 64, band_y0_ = 0, band_count_ = 0, row_ = 0;
  std::vector<unsigned char> band_;
};

class GdalSource : public SliceSource {
 public:
  GdalSource(std::vector<std::string> names, std::vector<int> bands) : names_(std::move(names)), bands_(std::move(bands)) {
    std::vector<int> chosen;
    auto ds = open_checked(names_[0], bands_, &info_, &chosen);
    geo = ds->georef();
    // Fail fast on data that is not there (a VRT naming a missing tile, a
    // truncated JPEG 2000): the first row must read.
    std::vector<unsigned char> row(static_cast<size_t>(info_.width) * chosen.size() * sample_bytes(info_.pixel_type));
    ds->read(0, 0, info_.width, 1, chosen, info_.pixel_type, row.data());
  }
  int count() const override { return static_cast<int>(names_.size()); }
  const SliceInfo& info() const override { return info_; }
  std::string name(int z) const override { return names_[z]; }
  std::unique_ptr<RowReader> open(int z) const override {
    return std::make_unique<GdalRows>(names_[z], bands_, info_, names_[0]);
  }

 private:
  std::vector<std::string> names_;
  std::vector<int> bands_;
  SliceInfo info_;
};

}  // namespace

std::unique_ptr<SliceSource> open_gdal_slices(const std::vector<std::string>& names, const std::vector<int>& bands) {
  if (names.empty()) throw IoError("(no input)", "give a dataset GDAL reads");
  return std::make_unique<GdalSource>(names, bands);
}

}  // namespace lw
