#include "python/array_slice_source.h"

#include <cstdint>

namespace lw::py {
namespace {

// One row of W pixels of C interleaved samples -> C planes of W floats.
template <class S>
class ArrayRows : public RowReader {
 public:
  ArrayRows(const S* data, int width, int channels) : data_(data), width_(width), channels_(channels) {}
  void next(float* planes) override {
    for (int c = 0; c < channels_; ++c)
      for (int x = 0; x < width_; ++x) planes[static_cast<size_t>(c) * width_ + x] = static_cast<float>(data_[x * channels_ + c]);
    data_ += static_cast<size_t>(width_) * channels_;
  }

 private:
  const S* data_;
  int width_, channels_;
};

}  // namespace

std::vector<std::string> default_channel_names(int channels) {
  switch (channels) {
    case 1: return {"Y"};
    case 2: return {"Y", "A"};
    case 3: return {"R", "G", "B"};
    case 4: return {"R", "G", "B", "A"};
    default: break;
  }
  std::vector<std::string> names;
  for (int c = 0; c < channels; ++c) names.push_back("C" + std::to_string(c));
  return names;
}

ArraySliceSource::ArraySliceSource(pybind11::array array, PixelType type, std::vector<std::string> channel_names)
    : array_(std::move(array)) {
  info_.pixel_type = type;
  slices_ = static_cast<int>(array_.shape(0));
  info_.height = static_cast<int>(array_.shape(1));
  info_.width = static_cast<int>(array_.shape(2));
  info_.channels = std::move(channel_names);
  data_ = static_cast<const char*>(array_.data());
  kind_ = array_.dtype().kind();
  item_size_ = array_.itemsize();
}

std::string ArraySliceSource::name(int slice) const {
  return slices_ == 1 ? "<array>" : "<array slice " + std::to_string(slice) + ">";
}

std::unique_ptr<RowReader> ArraySliceSource::open(int slice) const {
  const int C = static_cast<int>(info_.channels.size());
  const char* p = data_ + static_cast<size_t>(slice) * info_.height * info_.width * C * item_size_;
  if (kind_ == 'u' && item_size_ == 1) return std::make_unique<ArrayRows<uint8_t>>(reinterpret_cast<const uint8_t*>(p), info_.width, C);
  if (kind_ == 'u') return std::make_unique<ArrayRows<uint16_t>>(reinterpret_cast<const uint16_t*>(p), info_.width, C);
  if (kind_ == 'i') return std::make_unique<ArrayRows<int16_t>>(reinterpret_cast<const int16_t*>(p), info_.width, C);
  if (item_size_ == 4) return std::make_unique<ArrayRows<float>>(reinterpret_cast<const float*>(p), info_.width, C);
  return std::make_unique<ArrayRows<double>>(reinterpret_cast<const double*>(p), info_.width, C);
}

}  // namespace lw::py
