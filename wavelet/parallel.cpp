#include "wavelet/parallel.h"

#include <algorithm>
#include <condition_variable>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace lw {

int hardware_threads() {
  // Read once: the pool is sized from it.
  static const int threads = [] {
    if (const char* env = std::getenv("LENSWAVE_THREADS")) {
      const int n = std::atoi(env);
      if (n > 0) return std::min(n, 1024);
    }
    return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  }();
  return threads;
}

namespace {

thread_local bool t_in_job = false;  // nested parallel_for calls run inline

// Workers are started once and reused: creating threads (and their fresh
// stacks and scratch buffers) on every level would cost more than the level.
class Pool {
 public:
  static Pool& get() {
    static Pool pool;
    return pool;
  }

  void run(int chunks, const std::function<void(int)>& job) {
    std::unique_lock<std::mutex> call_lock(call_mu_);  // one parallel_for at a time
    ensure_workers(chunks - 1);
    {
      std::lock_guard<std::mutex> lock(mu_);
      job_ = &job;
      next_ = 1;  // chunk 0 runs on the calling thread
      chunks_ = chunks;
      pending_ = chunks - 1;
      error_ = nullptr;
      ++generation_;
    }
    cv_.notify_all();
    run_chunk(job, 0);
    std::unique_lock<std::mutex> lock(mu_);
    done_cv_.wait(lock, [&] { return pending_ == 0; });
    job_ = nullptr;
    if (error_) std::rethrow_exception(error_);
  }

  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      stop_ = true;
    }
    cv_.notify_all();
    for (std::thread& t : workers_) t.join();
  }

 private:
  void run_chunk(const std::function<void(int)>& job, int c) {
    const bool outer = t_in_job;
    t_in_job = true;
    try {
      job(c);
    } catch (...) {
      t_in_job = outer;
      std::lock_guard<std::mutex> lock(mu_);
      if (!error_) error_ = std::current_exception();
      return;
    }
    t_in_job = outer;
  }

  void ensure_workers(int n) {
    while (static_cast<int>(workers_.size()) < n) workers_.emplace_back([this] { loop(); });
  }

  void loop() {
    long seen = 0;
    std::unique_lock<std::mutex> lock(mu_);
    for (;;) {
      cv_.wait(lock, [&] { return stop_ || (generation_ != seen && next_ < chunks_); });
      if (stop_) return;
      while (job_ && next_ < chunks_) {
        const int c = next_++;
        const std::function<void(int)>* job = job_;
        lock.unlock();
        run_chunk(*job, c);
        lock.lock();
        if (--pending_ == 0) done_cv_.notify_all();
      }
      seen = generation_;
    }
  }

  std::mutex call_mu_, mu_;
  std::condition_variable cv_, done_cv_;
  std::vector<std::thread> workers_;
  const std::function<void(int)>* job_ = nullptr;
  int next_ = 0, chunks_ = 0, pending_ = 0;
  long generation_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace

void parallel_for(int count, int threads, const std::function<void(int, int)>& fn) {
  if (count <= 0) return;
  if (threads <= 0) threads = hardware_threads();
  const int chunks = std::min(threads, count);
  if (chunks <= 1 || t_in_job) {
    fn(0, count);
    return;
  }
  Pool::get().run(chunks, [&](int c) {
    const int b = static_cast<int>(static_cast<long long>(count) * c / chunks);
    const int e = static_cast<int>(static_cast<long long>(count) * (c + 1) / chunks);
    if (b < e) fn(b, e);
  });
}

}  // namespace lw
