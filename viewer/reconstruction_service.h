// Reconstructions for the viewer, off the UI thread: context images and
// query-window close-ups, computed by worker threads through the engine
// (RoiReconstructor via io/), cached per (part, window, level) in an LRU
// cache, with neighbouring parts prefetched. The UI asks every frame and
// shows what is ready; `on_result` wakes it when something arrives (the
// viewer passes glfwPostEmptyEvent). Nothing here touches GL.
//
// "part" is the store's part index (0 .. parts()-1), not the dataset slice
// a part holds (a `--slices 2-3` store has parts 0 and 1 = slices 2 and 3).
#pragma once
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <set>
#include <memory>
#include <mutex>
#include <thread>
#include <tuple>
#include <vector>

#include "common/image.h"
#include "store/store.h"
#include "viewer/lru_cache.h"
#include "wavelet/roi.h"

namespace lw::viewer {

// Interleaved float samples in the input's units.
struct ViewImage {
  int width = 0, height = 0, channels = 1;
  std::vector<float> data;  // width * height * channels
  const float* at(int x, int y) const { return data.data() + (static_cast<size_t>(y) * width + x) * channels; }
};

// A close-up: the window, and the fraction of the coefficients it reads that
// are used (the largest by band-weighted magnitude; 1: all).
struct CloseupRequest {
  RoiRequest roi;
  float keep = 1;
};

class ReconstructionService {
 public:
  // `on_result` runs on a worker thread after each result is stored.
  ReconstructionService(std::shared_ptr<const StoreReader> store, int workers, std::function<void()> on_result = {});
  ~ReconstructionService();

  // The image if ready (else nullptr, and it is queued ahead of prefetches).
  // A request that failed is not retried (take_error says why).
  std::shared_ptr<const ViewImage> context(int part, int level);
  std::shared_ptr<const ViewImage> closeup(int part, const CloseupRequest& window);
  // Low priority: the same images for other parts.
  void prefetch(int part, int level, const std::vector<CloseupRequest>& windows);
  // The part on screen: queued work for parts further than `radius`
  // away is dropped, so fast scrubbing never waits behind stale requests.
  void focus(int part, int radius);
  // True when nothing is queued or running.
  bool idle();
  // Blocks until every queued request is done (scripted modes).
  void wait_idle();
  // The first error a worker hit since the last call ("" if none).
  std::string take_error();

 private:
  using Key = std::tuple<int, int, int, int, int, int, float>;  // part, level, x, y, size, r, keep (size 0: context)
  static Key key_of(int part, const CloseupRequest& w);
  struct Job {
    Key key;
    bool urgent;
  };
  std::shared_ptr<const ViewImage> get(const Key& key, bool urgent);
  void work();
  std::shared_ptr<ViewImage> compute(const Key& key);

  std::shared_ptr<const StoreReader> store_;
  std::mutex mu_;
  std::condition_variable cv_, idle_cv_;
  std::deque<Job> queue_;
  std::function<void()> on_result_;
  LruCache<Key, std::shared_ptr<const ViewImage>> cache_;  // 1 GiB of samples
  std::set<Key> in_flight_, failed_;
  // Whole padded context levels per (part, level), the starting point of
  // close-ups: a few parts' worth, the least recently used dropped first.
  LruCache<std::pair<int, int>, std::shared_ptr<const Image>> levels_{64};
  int busy_ = 0;
  bool stop_ = false;
  std::string error_;
  std::vector<std::thread> threads_;
};

}  // namespace lw::viewer
