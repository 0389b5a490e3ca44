// Shared helpers for the tests: random planes and comparisons.
#pragma once
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "wavelet/plane.h"

namespace lw::test {

template <class T>
std::vector<T> random_plane(int w, int h, std::mt19937& rng, double lo = -1.0, double hi = 1.0) {
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<T> v(static_cast<size_t>(w) * h);
  for (T& x : v) x = static_cast<T>(u(rng));
  return v;
}

template <class T>
double max_abs(const std::vector<T>& v) {
  double m = 0;
  for (T x : v) m = std::max(m, std::fabs(static_cast<double>(x)));
  return m;
}

template <class T>
double max_abs_diff(const std::vector<T>& a, const std::vector<T>& b) {
  double m = 0;
  for (size_t i = 0; i < a.size(); ++i) m = std::max(m, std::fabs(static_cast<double>(a[i]) - b[i]));
  return m;
}

template <class T>
PlaneView<T> view(std::vector<T>& v, int w, int h) {
  return {v.data(), w, w, h};
}

// A private folder for this test process: /tmp/lenswave_<tag>_<pid>,
// removed when the process ends (set LENSWAVE_KEEP_TEST_DIRS to keep it).
inline std::string temp_dir(const std::string& tag) {
  struct Cleanup {
    std::vector<std::string> dirs;
    ~Cleanup() {
      if (std::getenv("LENSWAVE_KEEP_TEST_DIRS")) return;
      for (const std::string& d : dirs) {
        std::error_code ec;
        std::filesystem::remove_all(d, ec);
      }
    }
  };
  static Cleanup cleanup;
  const std::string d = std::filesystem::temp_directory_path() / ("lenswave_" + tag + "_" + std::to_string(getpid()));
  std::filesystem::create_directories(d);
  if (std::find(cleanup.dirs.begin(), cleanup.dirs.end(), d) == cleanup.dirs.end()) cleanup.dirs.push_back(d);
  return d;
}

// Runs a shell command as a user would: exit code and stdout+stderr.
inline std::pair<int, std::string> run_command(const std::string& cmd) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  std::string out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

}  // namespace lw::test
