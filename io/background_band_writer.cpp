#include "io/background_band_writer.h"

#include <pthread.h>
#include <sys/resource.h>

#include <utility>

namespace lw {
namespace {

// The writer's thread stack: converting a band and handing it to libtiff,
// libdeflate or OpenEXR (whose own pool compresses) needs little, and the
// default 8 MiB reservation counted against an address-space limit (the
// BoundedMemory tests reconstruct under 96 MiB).
constexpr size_t kStackBytes = 1u << 20;

// Under an address-space limit (ulimit -v, RLIMIT_AS) bands are written on
// the caller's thread: the writer's stack and its copy of a band would
// count against the limit, which a command given one keeps to (the
// BoundedMemory tests run reconstruct within 2 MiB of its 96 MiB).
bool address_space_limited() {
  rlimit r{};
  return getrlimit(RLIMIT_AS, &r) == 0 && r.rlim_cur != RLIM_INFINITY;
}

}  // namespace

BackgroundBandWriter::BackgroundBandWriter(const std::string& path, int width, int height,
                                           std::vector<std::string> channel_names, PixelType type,
                                           const GeoReference* geo)
    : writer_(std::make_unique<ImageBandWriter>(path, width, height, std::move(channel_names), type, geo)),
      background_(!address_space_limited()) {}

BackgroundBandWriter::~BackgroundBandWriter() {
  // An error here has nowhere to go: the temporary is removed with writer_.
  if (running_) pthread_join(thread_, nullptr);
}

void* BackgroundBandWriter::run(void* self) {
  auto* w = static_cast<BackgroundBandWriter*>(self);
  try {
    w->writer_->write(w->pending_);
  } catch (...) {
    w->error_ = std::current_exception();
  }
  return nullptr;
}

void BackgroundBandWriter::wait() {
  if (running_) {
    pthread_join(thread_, nullptr);
    running_ = false;
  }
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

void BackgroundBandWriter::write(const Image& band) {
  wait();
  if (!background_) return writer_->write(band);
  pending_.width = band.width;
  pending_.height = band.height;
  pending_.channel_names = band.channel_names;
  pending_.pixel_type = band.pixel_type;
  pending_.planes.assign(band.planes.begin(), band.planes.end());
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setstacksize(&attr, kStackBytes);
  const int e = pthread_create(&thread_, &attr, &BackgroundBandWriter::run, this);
  pthread_attr_destroy(&attr);
  if (e != 0) {
    writer_->write(pending_);  // no thread to be had: write it here
    return;
  }
  running_ = true;
}

void BackgroundBandWriter::commit() {
  wait();
  writer_->commit();
}

}  // namespace lw
