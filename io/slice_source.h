// Where a dataset's slices come from: one image, a folder, a glob or a list
// of images (natural order: slice2 before slice10), a multi-page TIFF, a
// NIfTI volume, a raw volume, or GDAL datasets (io/gdal_slice_source.h). Slices are read a band of rows at a time,
// so a slice never has to be whole in memory.
#pragma once
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "common/georef.h"
#include "common/image.h"

namespace lw {

struct SliceInfo {
  int width = 0, height = 0;
  std::vector<std::string> channels;
  PixelType pixel_type = PixelType::kFloat;
};

// Rows of one slice, top to bottom.
class RowReader {
 public:
  virtual ~RowReader() = default;
  // The next row: channels() planes of width samples, channel after channel.
  virtual void next(float* planes) = 0;
  // Passes over `rows` rows (a band of a distributed build starts lower).
  // `scratch` holds one row; readers that can seek do not touch it.
  virtual void skip(int rows, float* scratch) {
    for (int i = 0; i < rows; ++i) next(scratch);
  }
  // From now on next() gives only columns x0..x1-1 (planes of x1 - x0
  // samples): a block of a distributed build reads its columns alone.
  // False, and nothing changes, where the reader cannot.
  virtual bool columns(int x0, int x1) {
    (void)x0, (void)x1;
    return false;
  }
};

class SliceSource {
 public:
  virtual ~SliceSource() = default;
  virtual int count() const = 0;
  // Every slice has the first slice's size, channels and type; open()
  // throws IoError naming the file of one that does not.
  virtual const SliceInfo& info() const = 0;
  virtual std::string name(int slice) const = 0;
  virtual std::unique_ptr<RowReader> open(int slice) const = 0;
  // Voxel size (x, y, z); 1 where the input does not say.
  std::array<float, 3> spacing = {1, 1, 1};
  // The first slice's georeferencing (GeoTIFF inputs); invalid otherwise.
  GeoReference geo;
  // Whether a window of columns (RowReader::columns) costs about the window
  // alone: raw files seek to it, tiled images decode only its tiles, volumes
  // in memory copy it. False where every row is decoded whole whatever the
  // window (striped TIFF, PNG, PGM/PPM, GDAL): a plan's first stage then
  // cuts rows, since each column block would decode every row of its band.
  bool column_windows = false;
};

// Raw volume: "WxHxD:uint8|uint16|float32[:le|be]" (little-endian default).
struct RawSpec {
  int width = 0, height = 0, depth = 0;
  PixelType type = PixelType::kUInt8;
  bool big_endian = false;
};
RawSpec parse_raw_spec(const std::string& spec);  // throws std::invalid_argument

// Picks the source for the command line's inputs. GDAL reads the inputs
// is_gdal_input (io/gdal_slice_source.h) names, and every input when `bands`
// (1-based, --band) chooses some. Throws IoError.
std::unique_ptr<SliceSource> open_slices(const std::vector<std::string>& inputs, const RawSpec* raw = nullptr,
                                         const std::vector<int>& bands = {});

// One channel of one slice, whole (width x height, row-major). Throws
// IoError naming the slice's file when it has no such channel.
std::vector<float> read_slice_channel(const SliceSource& source, int slice, int channel);

// Natural order of file names: digit runs compare as numbers.
bool natural_less(const std::string& a, const std::string& b);

}  // namespace lw
