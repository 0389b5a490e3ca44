#include "io/store_reader.h"

#include <ImfFrameBuffer.h>
#include <ImfMultiPartInputFile.h>
#include <ImfTiledInputPart.h>

#include <cstring>
#include <exception>
#include <vector>

#include "io/io_error.h"
#include "io/store_exr.h"

namespace lw {

struct StoreReader::Impl {
  std::unique_ptr<Imf::MultiPartInputFile> exr;
  std::vector<float> buffer;
};

StoreReader::StoreReader(const std::string& path) : path_(path), impl_(std::make_unique<Impl>()) {
  try {
    impl_->exr = std::make_unique<Imf::MultiPartInputFile>(path.c_str());
  } catch (const std::exception& e) {
    throw IoError(path, std::string("cannot read OpenEXR: ") + e.what());
  }
  const int parts = impl_->exr->parts();
  if (parts <= 0) throw IoError(path, "no parts");
  for (int p = 0; p < parts; ++p) headers_.push_back(from_exr_header(impl_->exr->header(p), path));
  for (const PartHeader& h : headers_)
    if (h.filter != headers_[0].filter || h.levels != headers_[0].levels ||
        h.padded_width != headers_[0].padded_width || h.padded_height != headers_[0].padded_height)
      throw IoError(path, "slices of the store disagree on filter, levels or size");
}

StoreReader::~StoreReader() = default;

const PartHeader& StoreReader::header(int slice) const {
  if (slice < 0 || slice >= slices())
    throw IoError(path_, "slice " + std::to_string(slice) + " is outside 0.." + std::to_string(slices() - 1));
  return headers_[slice];
}

void StoreReader::read(int slice, int channel, const Rect& r, float* dst, std::ptrdiff_t dst_stride) const {
  const PartHeader& h = header(slice);
  if (r.width <= 0 || r.height <= 0) return;
  if (r.x < 0 || r.y < 0 || r.x + r.width > h.padded_width || r.y + r.height > h.padded_height || channel < 0 ||
      channel >= static_cast<int>(h.channels.size()))
    throw IoError(path_, "internal: read outside the transform");
  const int T = h.tile_size;
  const int tx0 = r.x / T, tx1 = (r.x + r.width - 1) / T, ty0 = r.y / T, ty1 = (r.y + r.height - 1) / T;
  const int bx = tx0 * T, by = ty0 * T;
  const int bw = std::min((tx1 + 1) * T, h.padded_width) - bx, bh = std::min((ty1 + 1) * T, h.padded_height) - by;
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<float>& buf = impl_->buffer;
  buf.resize(static_cast<size_t>(bw) * bh);
  try {
    Imf::TiledInputPart in(*impl_->exr, slice);
    Imf::FrameBuffer fb;
    fb.insert(h.channels[channel],
              Imf::Slice::Make(Imf::FLOAT, buf.data(), Imath::V2i(bx, by), bw, bh, sizeof(float), sizeof(float) * bw));
    in.setFrameBuffer(fb);
    in.readTiles(tx0, tx1, ty0, ty1);
  } catch (const std::exception& e) {
    throw IoError(path_, std::string("cannot read tiles of slice ") + std::to_string(slice) + ": " + e.what());
  }
  tiles_read_ += static_cast<long long>(tx1 - tx0 + 1) * (ty1 - ty0 + 1);
  for (int y = 0; y < r.height; ++y)
    std::memcpy(dst + y * dst_stride, buf.data() + static_cast<size_t>(r.y - by + y) * bw + (r.x - bx),
                sizeof(float) * r.width);
}

}  // namespace lw
