#include "viewer/reconstruction_service.h"

#include <algorithm>
#include <cstdlib>
#include <utility>

#include "pipeline/reconstruct.h"
#include "pipeline/transform_build.h"
#include "store/byte_source.h"

namespace lw::viewer {

ReconstructionService::ReconstructionService(std::shared_ptr<const StoreReader> store, int workers,
                                             std::function<void()> on_result)
    : store_(std::move(store)),
      on_result_(std::move(on_result)),
      cache_(size_t(512) << 20, [](const std::shared_ptr<const ViewImage>& v) { return v->data.size() * sizeof(float); }),
      tiles_(size_t(192) << 20, [](const std::shared_ptr<const ViewImage>& v) { return v->data.size() * sizeof(float); }),
      levels_(size_t(256) << 20, [](const std::shared_ptr<const Image>& i) { return i->planes.size() * sizeof(float); }) {
  // Every worker reads through the one reader: reads are thread-safe and
  // share its tile cache, whatever the store's format.
  for (int i = 0; i < std::max(1, workers); ++i) threads_.emplace_back([this] { work(); });
}

ReconstructionService::~ReconstructionService() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  for (std::thread& t : threads_) t.join();
}

std::shared_ptr<const ViewImage> ReconstructionService::context(int part, int level) {
  return get({kContext, part, level, 0, 0, 0, 0, 1.f}, true);
}

ReconstructionService::Key ReconstructionService::key_of(int part, const CloseupRequest& w) {
  return {kCloseup, part, w.roi.level, w.roi.x, w.roi.y, w.roi.width, w.roi.levels_up, w.keep};
}

ContextTileGrid ReconstructionService::tile_grid(int part, int level) const {
  return context_tile_grid(store_->header(part), level, kTileSize);
}

std::shared_ptr<const ViewImage> ReconstructionService::tile(int part, const ContextTile& t, bool urgent) {
  return get(key_of(part, t), urgent);
}

void ReconstructionService::keep_tiles(const std::set<std::tuple<int, int, int, int>>& wanted) {
  std::lock_guard<std::mutex> lock(mu_);
  for (auto it = queue_.begin(); it != queue_.end();) {
    const Key& k = it->key;
    if (std::get<0>(k) == kTile && !wanted.count({std::get<1>(k), std::get<2>(k), std::get<3>(k), std::get<4>(k)})) {
      in_flight_.erase(k);
      it = queue_.erase(it);
    } else {
      ++it;
    }
  }
  if (queue_.empty() && busy_ == 0) idle_cv_.notify_all();
}

std::shared_ptr<const ViewImage> ReconstructionService::closeup(int part, const CloseupRequest& w) {
  return get(key_of(part, w), true);
}

void ReconstructionService::prefetch(int part, int level, const std::vector<CloseupRequest>& windows) {
  get({kContext, part, level, 0, 0, 0, 0, 1.f}, false);
  for (const CloseupRequest& w : windows) get(key_of(part, w), false);
}

std::shared_ptr<const ViewImage> ReconstructionService::get(const Key& key, bool urgent) {
  std::lock_guard<std::mutex> lock(mu_);
  if (const auto* hit = (std::get<0>(key) == kTile ? tiles_ : cache_).find(key)) return *hit;
  if (failed_.count(key)) return nullptr;
  if (!in_flight_.count(key)) {
    in_flight_.insert(key);
    if (urgent) queue_.push_front({key, true});
    else queue_.push_back({key, false});
    cv_.notify_one();
  } else if (urgent) {
    // Asked for now: move a queued prefetch of it to the front.
    auto q = std::find_if(queue_.begin(), queue_.end(), [&](const Job& j) { return j.key == key; });
    if (q != queue_.end() && !q->urgent) {
      queue_.erase(q);
      queue_.push_front({key, true});
    }
  }
  return nullptr;
}

void ReconstructionService::focus(int part, int radius) {
  std::lock_guard<std::mutex> lock(mu_);
  for (auto it = queue_.begin(); it != queue_.end();) {
    if (std::abs(std::get<1>(it->key) - part) > radius) {
      in_flight_.erase(it->key);
      it = queue_.erase(it);
    } else {
      ++it;
    }
  }
  if (queue_.empty() && busy_ == 0) idle_cv_.notify_all();
}

bool ReconstructionService::idle() {
  std::lock_guard<std::mutex> lock(mu_);
  return queue_.empty() && busy_ == 0;
}

void ReconstructionService::wait_idle() {
  std::unique_lock<std::mutex> lock(mu_);
  idle_cv_.wait(lock, [&] { return queue_.empty() && busy_ == 0; });
}

bool ReconstructionService::take_source_changed() {
  std::lock_guard<std::mutex> lock(mu_);
  return std::exchange(source_changed_, false);
}

std::string ReconstructionService::take_error() {
  std::lock_guard<std::mutex> lock(mu_);
  std::string e;
  e.swap(error_);
  return e;
}

std::shared_ptr<const Image> ReconstructionService::whole_level(int part, int level) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (const auto* hit = levels_.find({part, level})) return *hit;
  }
  auto whole = std::make_shared<const Image>(reconstruct_level(*store_, part, level, false));
  std::lock_guard<std::mutex> lock(mu_);
  levels_.put({part, level}, whole);
  return whole;
}

std::shared_ptr<ViewImage> ReconstructionService::compute(const Key& key) {
  const StoreReader& reader = *store_;
  const auto [kind, part, level, x, y, size, r, keep] = key;
  const PartHeader& h = reader.header(part);
  // A close-up starts from the whole padded level only where that is small;
  // of a fine level of a huge store it reads just its own store tiles.
  const bool small_level = static_cast<long long>(h.padded_width >> level) * (h.padded_height >> level) <= kWholeLevelSamples;
  Image img;
  if (kind == kTile) {
    img = reconstruct_context_tile(reader, part, tile_grid(part, level), {level, x, y});
  } else if (kind == kContext) {
    // The context as shown: cropped to the original image's footprint (a
    // level that is not balanced-padded comes back cropped already).
    const LevelExtent e = original_extent(h, level);
    if (!small_level) {
      img = reconstruct_level(reader, part, level, true);
    } else {
      const std::shared_ptr<const Image> whole = whole_level(part, level);
      img = *whole;
      if (e.width < whole->width || e.height < whole->height) {
        img.width = std::min(whole->width, e.width);
        img.height = std::min(whole->height, e.height);
        img.planes.resize(static_cast<size_t>(img.width) * img.height * img.channels());
        for (int c = 0; c < img.channels(); ++c)
          for (int yy = 0; yy < img.height; ++yy)
            std::copy_n(whole->plane(c) + static_cast<size_t>(yy) * whole->width, img.width,
                        img.plane(c) + static_cast<size_t>(yy) * img.width);
      }
    }
  } else if (small_level) {
    img = reconstruct_roi(reader, part, RoiRequest{level, x, y, size, size, r}, *whole_level(part, level), keep);
  } else {
    img = reconstruct_roi(reader, part, RoiRequest{level, x, y, size, size, r}, keep);
  }
  auto v = std::make_shared<ViewImage>();
  v->width = img.width;
  v->height = img.height;
  v->channels = img.channels();  // every channel: the display picks which it shows
  const size_t n = static_cast<size_t>(img.width) * img.height;
  if (v->channels == 1) {
    // One plane is already interleaved: moved, not zero-filled and copied
    // (a fresh zeroed buffer per result cost more than its reconstruction).
    img.planes.resize(n);
    v->data = std::move(img.planes);
  } else {
    v->data.resize(n * v->channels);
    for (int c = 0; c < v->channels; ++c)
      for (size_t i = 0; i < n; ++i) v->data[i * v->channels + c] = img.plane(c)[i];
  }
  return v;
}

void ReconstructionService::work() {
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    cv_.wait(lock, [&] { return stop_ || !queue_.empty(); });
    if (stop_) return;
    const Job job = queue_.front();
    queue_.pop_front();
    ++busy_;
    lock.unlock();
    std::shared_ptr<ViewImage> result;
    std::string err;
    bool changed = false;
    try {
      result = compute(job.key);
    } catch (const SourceChangedError& e) {
      err = e.what();
      changed = true;
    } catch (const std::exception& e) {
      err = e.what();
    }
    lock.lock();
    source_changed_ |= changed;
    --busy_;
    in_flight_.erase(job.key);
    if (result) {
      (std::get<0>(job.key) == kTile ? tiles_ : cache_).put(job.key, std::move(result));
    } else {
      failed_.insert(job.key);
      if (error_.empty()) error_ = err;
    }
    if (queue_.empty() && busy_ == 0) idle_cv_.notify_all();
    if (on_result_) {
      lock.unlock();
      on_result_();
      lock.lock();
    }
  }
}

}  // namespace lw::viewer
