#include "cli/progress.h"

#include <unistd.h>

#include <cstdio>

namespace lw::cli {

ProgressBar::ProgressBar(std::string label, bool quiet)
    : label_(std::move(label)), quiet_(quiet), tty_(isatty(2)), start_(std::chrono::steady_clock::now()) {}

void ProgressBar::update(long long done, long long total) {
  if (quiet_ || total <= 0) return;
  if (!drawn_ && done == 0) start_ = std::chrono::steady_clock::now();
  const double f = static_cast<double>(done) / total;
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = secs > 0 ? done / secs / 1e6 : 0;
  const double eta = f > 0 ? secs * (1 - f) / f : 0;
  const int pct = static_cast<int>(f * 100);
  if (!tty_) {
    if (pct / 10 == last_decile_) return;
    last_decile_ = pct / 10;
  }
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(f * kWidth);
  std::fprintf(stderr, "%s%s [%.*s%*s] %3d%% %7.1f MPix/s ETA %d:%02d%s", tty_ ? "\r" : "", label_.c_str(), filled,
               "##############################", kWidth - filled, "", pct, rate, static_cast<int>(eta) / 60,
               static_cast<int>(eta) % 60, tty_ ? "" : "\n");
  drawn_ = true;
}

void ProgressBar::finish() {
  if (drawn_ && tty_) std::fprintf(stderr, "\n");
  drawn_ = false;
}

}  // namespace lw::cli
