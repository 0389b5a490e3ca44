// Shared helpers for the tests: random planes and comparisons.
#pragma once
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <string>
#include <utility>
#include <type_traits>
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

// Samples as the build hands them to the engines: 8-bit-range floats for the
// float transform, 16-bit integers for the integer one.
template <class T>
std::vector<T> engine_samples(int w, int h, std::mt19937& rng) {
  if constexpr (std::is_integral_v<T>) {
    std::vector<T> v(static_cast<size_t>(w) * h);
    for (T& x : v) x = static_cast<T>(rng() % 65536);
    return v;
  } else {
    return random_plane<T>(w, h, rng, 0, 255);
  }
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


// AddressSanitizer reserves terabytes of address space for its shadow, so
// RLIMIT_AS cannot bound a sanitized process: tests that rely on it skip.
#if defined(__SANITIZE_ADDRESS__) || defined(LENSWAVE_SANITIZED)
#define LENSWAVE_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define LENSWAVE_TEST_SANITIZED 1
#endif
#endif
#ifndef LENSWAVE_TEST_SANITIZED
#define LENSWAVE_TEST_SANITIZED 0
#endif
inline constexpr bool kSanitized = LENSWAVE_TEST_SANITIZED;

// Limits for a child process; 0 = none.
struct ChildLimits {
  long long address_space_bytes = 0;  // RLIMIT_AS, set in the child before it runs
  int seconds = 0;                    // wall clock: SIGKILL after this long
  int open_files = 0;                 // RLIMIT_NOFILE, when > 0
};

struct ChildResult {
  bool exited = false;   // exited normally (else killed by `signal`)
  int code = -1;         // exit status when exited
  int signal = 0;        // the signal that ended it
  bool timed_out = false;
  long long max_rss_kib = 0;  // peak resident set size (getrusage of the child)
  double seconds = 0;
  std::string out;  // stdout and stderr together
  bool ok() const { return exited && code == 0 && !timed_out; }
  std::string describe() const {
    std::string s = timed_out ? "timed out" : exited ? "exit " + std::to_string(code) : "killed by signal " + std::to_string(signal);
    return s + ", peak RSS " + std::to_string(max_rss_kib / 1024) + " MiB, " + std::to_string(seconds) + " s\n" + out;
  }
};

// Runs `body` in a forked child under `limits` (its return value is the
// exit status; an exception escaping it is exit 3, its what() printed) and
// waits for it. The child's stdout and stderr are captured.
inline ChildResult run_in_child(const std::function<int()>& body, const ChildLimits& limits = {}) {
  char log[] = "/tmp/lenswave_child_XXXXXX";
  const int fd = mkstemp(log);
  if (fd < 0) return {};
  std::fflush(nullptr);
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(fd, 1);
    dup2(fd, 2);
    if (limits.address_space_bytes > 0) {
      const rlimit r{static_cast<rlim_t>(limits.address_space_bytes), static_cast<rlim_t>(limits.address_space_bytes)};
      setrlimit(RLIMIT_AS, &r);
    }
    if (limits.open_files > 0) {
      const rlimit r{static_cast<rlim_t>(limits.open_files), static_cast<rlim_t>(limits.open_files)};
      setrlimit(RLIMIT_NOFILE, &r);
    }
    int code = 3;
    try {
      code = body();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "uncaught exception: %s\n", e.what());
    } catch (...) {
      std::fprintf(stderr, "uncaught exception\n");
    }
    std::fflush(nullptr);
    _exit(code);
  }
  ChildResult res;
  int status = 0;
  rusage ru{};
  for (;;) {
    const pid_t w = wait4(pid, &status, limits.seconds > 0 ? WNOHANG : 0, &ru);
    if (w == pid) break;
    if (w < 0 && errno != EINTR) break;
    if (limits.seconds > 0 && std::chrono::steady_clock::now() - start > std::chrono::seconds(limits.seconds)) {
      res.timed_out = true;
      kill(pid, SIGKILL);
      wait4(pid, &status, 0, &ru);
      break;
    }
    if (w == 0) usleep(2000);
  }
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  res.exited = WIFEXITED(status);
  res.code = res.exited ? WEXITSTATUS(status) : -1;
  res.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  res.max_rss_kib = ru.ru_maxrss;
  close(fd);
  std::ifstream in(log, std::ios::binary);
  res.out.assign(std::istreambuf_iterator<char>(in), {});
  std::remove(log);
  return res;
}

// Runs a program (argv[0] is its path) in a child under `limits`, with
// `env` ("NAME=value") added to this process's environment.
inline ChildResult run_program(const std::vector<std::string>& argv, const ChildLimits& limits,
                               const std::vector<std::string>& env = {}) {
  return run_in_child(
      [&] {
        for (const std::string& e : env) putenv(const_cast<char*>(e.c_str()));
        std::vector<char*> args;
        for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
        args.push_back(nullptr);
        execv(args[0], args.data());
        std::perror(args[0]);
        return 127;
      },
      limits);
}

}  // namespace lw::test
