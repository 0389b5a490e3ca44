#include "viewer/reconstruction_service.h"

#include <algorithm>
#include <cstdlib>

#include "io/transform_jobs.h"

namespace lw::viewer {

ReconstructionService::ReconstructionService(std::shared_ptr<const StoreReader> store, int workers)
    : store_(std::move(store)) {
  // A compact store's reader needs no lock and shares one tile cache: every
  // worker uses it. OpenEXR stores get a reader per worker (one lock each).
  if (!store_->compact())
    for (int i = 0; i < std::max(1, workers); ++i) readers_.push_back(std::make_unique<StoreReader>(store_->path()));
  for (int i = 0; i < std::max(1, workers); ++i) threads_.emplace_back([this, i] { work(i); });
}

ReconstructionService::~ReconstructionService() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  for (std::thread& t : threads_) t.join();
}

std::shared_ptr<const ViewImage> ReconstructionService::context(int slice, int level) {
  return get({slice, level, 0, 0, 0, 0, 1.f}, true);
}

ReconstructionService::Key ReconstructionService::key_of(int slice, const CloseupRequest& w) {
  return {slice, w.roi.level, w.roi.x, w.roi.y, w.roi.width, w.roi.levels_up, w.keep};
}

std::shared_ptr<const ViewImage> ReconstructionService::closeup(int slice, const CloseupRequest& w) {
  return get(key_of(slice, w), true);
}

void ReconstructionService::prefetch(int slice, int level, const std::vector<CloseupRequest>& windows) {
  get({slice, level, 0, 0, 0, 0, 1.f}, false);
  for (const CloseupRequest& w : windows) get(key_of(slice, w), false);
}

std::shared_ptr<const ViewImage> ReconstructionService::get(const Key& key, bool urgent) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = cache_.find(key);
  if (it != cache_.end()) {
    lru_.remove(key);
    lru_.push_front(key);
    return it->second;
  }
  if (!in_flight_.count(key)) {
    in_flight_[key] = true;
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

void ReconstructionService::focus(int slice, int radius) {
  std::lock_guard<std::mutex> lock(mu_);
  for (auto it = queue_.begin(); it != queue_.end();) {
    if (std::abs(std::get<0>(it->key) - slice) > radius) {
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

std::string ReconstructionService::take_error() {
  std::lock_guard<std::mutex> lock(mu_);
  std::string e;
  e.swap(error_);
  return e;
}

std::shared_ptr<ViewImage> ReconstructionService::compute(const Key& key, const StoreReader& reader) {
  const auto [slice, level, x, y, size, r, keep] = key;
  const int part = part_of_slice(reader, slice);
  std::shared_ptr<const Image> whole;
  {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = levels_.find({slice, level});
    if (it != levels_.end()) whole = it->second;
  }
  if (!whole) {
    whole = std::make_shared<const Image>(reconstruct_level(reader, part, level, false));
    std::lock_guard<std::mutex> lock(mu_);
    levels_[{slice, level}] = whole;
    if (levels_.size() > 64) levels_.erase(levels_.begin());  // small: a few slices' coarse levels
  }
  Image img;
  if (size == 0) {
    // The context as shown: cropped to the original image's footprint.
    const PartHeader& h = store_->header(part);
    img = *whole;
    if (h.fit == Fit::kPad) {
      img.width = std::min(whole->width, (h.original_width + (1 << level) - 1) >> level);
      img.height = std::min(whole->height, (h.original_height + (1 << level) - 1) >> level);
      img.planes.resize(static_cast<size_t>(img.width) * img.height * img.channels());
      for (int c = 0; c < img.channels(); ++c)
        for (int yy = 0; yy < img.height; ++yy)
          std::copy_n(whole->plane(c) + static_cast<size_t>(yy) * whole->width, img.width,
                      img.plane(c) + static_cast<size_t>(yy) * img.width);
    }
  } else {
    img = reconstruct_roi(reader, part, RoiRequest{level, x, y, size, size, r}, *whole, keep);
  }
  auto v = std::make_shared<ViewImage>();
  v->width = img.width;
  v->height = img.height;
  v->channels = std::min(img.channels(), 3);
  v->data.resize(static_cast<size_t>(v->width) * v->height * v->channels);
  const size_t n = static_cast<size_t>(img.width) * img.height;
  for (int c = 0; c < v->channels; ++c)
    for (size_t i = 0; i < n; ++i) v->data[i * v->channels + c] = img.plane(c)[i];
  return v;
}

void ReconstructionService::work(int index) {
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
    try {
      result = compute(job.key, readers_.empty() ? *store_ : *readers_[index]);
    } catch (const std::exception& e) {
      err = e.what();
    }
    lock.lock();
    --busy_;
    in_flight_.erase(job.key);
    if (result) {
      bytes_ += result->data.size() * sizeof(float);
      cache_[job.key] = result;
      lru_.push_front(job.key);
      while (bytes_ > capacity_ && lru_.size() > 1) {
        bytes_ -= cache_[lru_.back()]->data.size() * sizeof(float);
        cache_.erase(lru_.back());
        lru_.pop_back();
      }
    } else if (error_.empty()) {
      error_ = err;
    }
    if (queue_.empty() && busy_ == 0) idle_cv_.notify_all();
  }
}

}  // namespace lw::viewer
