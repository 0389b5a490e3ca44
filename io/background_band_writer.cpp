#include "io/background_band_writer.h"

namespace lw {

BackgroundBandWriter::BackgroundBandWriter(const std::string& path, int width, int height,
                                           std::vector<std::string> channel_names, PixelType type,
                                           const GeoReference* geo)
    : writer_(std::make_unique<ImageBandWriter>(path, width, height, std::move(channel_names), type, geo)) {}

BackgroundBandWriter::~BackgroundBandWriter() {
  // An error here has nowhere to go: the temporary is removed with writer_.
  if (writing_.valid()) writing_.wait();
}

void BackgroundBandWriter::wait() {
  if (writing_.valid()) writing_.get();  // rethrows the write's IoError
}

void BackgroundBandWriter::write(const Image& band) {
  wait();
  pending_.width = band.width;
  pending_.height = band.height;
  pending_.channel_names = band.channel_names;
  pending_.pixel_type = band.pixel_type;
  pending_.planes.assign(band.planes.begin(), band.planes.end());
  writing_ = std::async(std::launch::async, [this] { writer_->write(pending_); });
}

void BackgroundBandWriter::commit() {
  wait();
  writer_->commit();
}

}  // namespace lw
