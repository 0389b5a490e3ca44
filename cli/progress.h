// A progress bar on stderr: percentage, rate and ETA. Redrawn in place on a
// terminal; on a pipe or file, one line per 10%.
#pragma once
#include <chrono>
#include <string>

namespace lw::cli {

class ProgressBar {
 public:
  ProgressBar(std::string label, bool quiet);
  // done and total in samples (rate shown in MPix/s).
  void update(long long done, long long total);
  void finish();

 private:
  std::string label_;
  bool quiet_, tty_;
  int last_decile_ = -1;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace lw::cli
