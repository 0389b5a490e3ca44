// Reconstructions for the viewer, off the UI thread: whole (small) context
// levels, context tiles (a rectangle of a level, pipeline/context_tiles.h:
// a fine level of a huge store costs what is on screen) and query-window
// close-ups, computed by worker threads through the engine (RoiReconstructor
// via pipeline/), cached in LRU caches bounded in bytes, with neighbouring
// parts prefetched. The UI asks every frame and shows what is ready (never
// waiting); `on_result` wakes it when something arrives (the viewer passes
// glfwPostEmptyEvent). Nothing here touches GL.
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
#include "pipeline/context_tiles.h"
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
  // Context tiles of kTileSize (grid: tile_grid). `urgent` false: a prefetch.
  static constexpr int kTileSize = 256;
  ContextTileGrid tile_grid(int part, int level) const;
  std::shared_ptr<const ViewImage> tile(int part, const ContextTile& t, bool urgent);
  // Queued tiles not in `wanted` (part, level, column, row) are dropped:
  // the view moved on before a worker got to them.
  void keep_tiles(const std::set<std::tuple<int, int, int, int>>& wanted);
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
  // Whether a worker found the store's file replaced (SourceChangedError)
  // since the last call: the store must be opened again.
  bool take_source_changed();

 private:
  // kind, part, level, x, y, size, r, keep. Context: x = y = size = 0;
  // tile: x, y = column, row, size = kTileSize.
  enum Kind { kContext = 0, kCloseup = 1, kTile = 2 };
  using Key = std::tuple<int, int, int, int, int, int, int, float>;
  static Key key_of(int part, const CloseupRequest& w);
  static Key key_of(int part, const ContextTile& t) { return {kTile, part, t.level, t.column, t.row, kTileSize, 0, 1.f}; }
  std::shared_ptr<const Image> whole_level(int part, int level);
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
  LruCache<Key, std::shared_ptr<const ViewImage>> cache_;  // contexts and close-ups: 512 MiB of samples
  LruCache<Key, std::shared_ptr<const ViewImage>> tiles_;  // context tiles: 192 MiB
  std::set<Key> in_flight_, failed_;
  // Whole padded context levels per (part, level), the starting point of
  // close-ups, only of levels up to kWholeLevelSamples (a close-up of a
  // finer level reads its own store tiles): 256 MiB, least recent dropped.
  static constexpr long long kWholeLevelSamples = 2048 * 2048;
  LruCache<std::pair<int, int>, std::shared_ptr<const Image>> levels_;
  int busy_ = 0;
  bool stop_ = false;
  std::string error_;
  bool source_changed_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace lw::viewer
