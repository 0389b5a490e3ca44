#include "common/atomic_file.h"

#include <unistd.h>

#include <signal.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <mutex>
#include <cstdio>
#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "common/io_error.h"

namespace lw {

namespace {

// Temporaries being written, for the signal handler: SIGINT/SIGTERM/SIGHUP
// remove them before the process dies. Fixed slots, because a handler may
// only use async-signal-safe calls (unlink, raise), not locks or allocation.
constexpr int kSlots = 256;
constexpr size_t kPathMax = 4096;
char g_paths[kSlots][kPathMax];
std::atomic<bool> g_busy[kSlots];
std::atomic<bool> g_ready[kSlots];

extern "C" void remove_temporaries_and_die(int sig) {
  for (int i = 0; i < kSlots; ++i)
    if (g_ready[i].load()) unlink(g_paths[i]);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

void install_handlers_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction old {};
      sigaction(sig, nullptr, &old);
      if (old.sa_handler != SIG_DFL) continue;  // someone else handles it (or it is ignored)
      struct sigaction sa {};
      sa.sa_handler = remove_temporaries_and_die;
      sigemptyset(&sa.sa_mask);
      sigaction(sig, &sa, nullptr);
    }
  });
}

int register_temporary(const std::string& path) {
  if (path.size() >= kPathMax) return -1;
  install_handlers_once();
  for (int i = 0; i < kSlots; ++i) {
    bool expected = false;
    if (g_busy[i].compare_exchange_strong(expected, true)) {
      std::memcpy(g_paths[i], path.c_str(), path.size() + 1);
      g_ready[i].store(true);
      return i;
    }
  }
  return -1;  // more than kSlots outputs at once: those are not cleaned up on a signal
}

void unregister_temporary(int slot) {
  if (slot < 0) return;
  g_ready[slot].store(false);
  g_busy[slot].store(false);
}

std::string with_tag(const std::string& path, const std::string& tag) {
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return path + tag;
  return path.substr(0, dot) + tag + path.substr(dot);
}
}  // namespace

AtomicFile::AtomicFile(const std::string& final_path) : final_(final_path) {
  std::random_device rd;
  temp_ = with_tag(final_path, ".tmp-" + std::to_string(getpid()) + "-" + std::to_string(rd() % 100000));
  slot_ = register_temporary(temp_);
}

AtomicFile::~AtomicFile() {
  if (!committed_) std::remove(temp_.c_str());
  unregister_temporary(slot_);
}

void AtomicFile::commit() {
  if (std::rename(temp_.c_str(), final_.c_str()) != 0)
    throw IoError(final_, std::string("cannot rename finished output into place: ") + std::strerror(errno));
  committed_ = true;
  unregister_temporary(slot_);
  slot_ = -1;
}

void write_stream_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  AtomicFile file(path);
  std::ofstream out(file.temp_path(), std::ios::binary);
  if (!out) throw IoError(path, std::string("cannot write: ") + std::strerror(errno));
  write(out);
  out.close();
  if (!out) throw IoError(path, "cannot write (disk full?)");
  file.commit();
}

void refuse_output_over_input(const std::string& output, const std::vector<std::string>& inputs) {
  for (const std::string& in : inputs) {
    std::error_code ec;
    if (std::filesystem::equivalent(output, in, ec) && !ec)
      throw IoError(output, "is also an input ('" + in + "'); writing it would destroy that input: choose another output name");
  }
}

std::string lower_extension(const std::string& path) {
  const size_t slash = path.find_last_of('/'), dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string e = path.substr(dot + 1);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return e;
}

}  // namespace lw
