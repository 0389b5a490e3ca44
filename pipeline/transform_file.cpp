#include "pipeline/transform_file.h"

#include "store/store.h"

namespace lw {

void write_transform(const std::string& path, const TransformData& t) {
  const std::unique_ptr<StoreWriter> w = create_store(path, {t.header});
  const int W = t.header.padded_width, H = t.header.padded_height;
  for (size_t c = 0; c < t.header.channels.size(); ++c)
    for (int y = 0; y < H; ++y)
      w->put(0, static_cast<int>(c), y, 0, W, t.plane(static_cast<int>(c)) + static_cast<size_t>(y) * W);
  w->commit();
}

TransformData read_transform(const StoreReader& store, int part) {
  TransformData t;
  t.header = store.header(part);
  const int W = t.header.padded_width, H = t.header.padded_height;
  t.planes.resize(static_cast<size_t>(W) * H * t.header.channels.size());
  for (size_t c = 0; c < t.header.channels.size(); ++c)
    store.read(part, static_cast<int>(c), {0, 0, W, H}, t.plane(static_cast<int>(c)), W);
  return t;
}

TransformData read_transform(const std::string& path, int part) { return read_transform(*open_store(path), part); }

}  // namespace lw
