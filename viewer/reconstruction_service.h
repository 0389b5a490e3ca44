// Reconstructions for the viewer, off the UI thread: context images and
// query-window close-ups, computed by worker threads through the engine
// (RoiReconstructor via io/), cached per (slice, window, level), with
// neighbouring slices prefetched. The UI asks every frame and shows what is
// ready; nothing here touches GL.
#pragma once
#include <condition_variable>
#include <deque>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <tuple>
#include <vector>

#include "io/image.h"
#include "io/store_reader.h"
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
  ReconstructionService(std::shared_ptr<const StoreReader> store, int workers);
  ~ReconstructionService();

  // The image if ready (else nullptr, and it is queued ahead of prefetches).
  std::shared_ptr<const ViewImage> context(int slice, int level);
  std::shared_ptr<const ViewImage> closeup(int slice, const CloseupRequest& window);
  // Low priority: the same images for other slices.
  void prefetch(int slice, int level, const std::vector<CloseupRequest>& windows);
  // The slice on screen: queued work for slices further than `radius`
  // away is dropped, so fast scrubbing never waits behind stale requests.
  void focus(int slice, int radius);
  // True when nothing is queued or running.
  bool idle();
  // Blocks until every queued request is done (scripted modes).
  void wait_idle();
  // The first error a worker hit since the last call ("" if none).
  std::string take_error();

 private:
  using Key = std::tuple<int, int, int, int, int, int, float>;  // slice, level, x, y, size, r, keep (size 0: context)
  static Key key_of(int slice, const CloseupRequest& w);
  struct Job {
    Key key;
    bool urgent;
  };
  std::shared_ptr<const ViewImage> get(const Key& key, bool urgent);
  void work(int index);
  std::shared_ptr<ViewImage> compute(const Key& key, const StoreReader& reader);

  std::shared_ptr<const StoreReader> store_;
  std::mutex mu_;
  std::condition_variable cv_, idle_cv_;
  std::deque<Job> queue_;
  std::map<Key, std::shared_ptr<const ViewImage>> cache_;
  std::list<Key> lru_;  // most recent first
  std::map<Key, bool> in_flight_;
  // Whole padded context levels, the starting point of close-ups.
  std::map<std::pair<int, int>, std::shared_ptr<const Image>> levels_;
  size_t bytes_ = 0, capacity_ = size_t(1) << 30;
  int busy_ = 0;
  bool stop_ = false;
  std::string error_;
  std::vector<std::unique_ptr<StoreReader>> readers_;  // one per worker: tiles decode in parallel
  std::vector<std::thread> threads_;
};

}  // namespace lw::viewer
