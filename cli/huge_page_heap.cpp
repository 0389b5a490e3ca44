#include "cli/huge_page_heap.h"

#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include "cli/address_space_limit.h"

namespace lw::cli {
namespace {

// Set in the second run: "1:" + the caller's GLIBC_TUNABLES, or "0" when it
// had none.
constexpr const char* kMark = "LENSWAVE_HUGE_PAGE_HEAP";
constexpr const char* kTunables = "glibc.malloc.hugetlb=1:glibc.malloc.top_pad=67108864";

bool transparent_huge_pages_on() {
  std::ifstream f("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string mode;
  std::getline(f, mode);
  return mode.find("[always]") != std::string::npos || mode.find("[madvise]") != std::string::npos;
}

}  // namespace

void use_huge_page_heap(char** argv) {
#if defined(__SANITIZE_ADDRESS__)
  return;  // the sanitizer's allocator ignores glibc's tunables: nothing to gain
#endif
  if (const char* mark = std::getenv(kMark)) {
    if (std::strcmp(mark, "0") == 0) unsetenv("GLIBC_TUNABLES");
    else if (std::strncmp(mark, "1:", 2) == 0) setenv("GLIBC_TUNABLES", mark + 2, 1);
    else return;  // not ours: leave the environment alone
    unsetenv(kMark);
    return;
  }
  const char* caller = std::getenv("GLIBC_TUNABLES");
  if (caller && std::strstr(caller, "glibc.malloc.hugetlb")) return;
  // A heap growing in 64 MiB steps spends address space to save faults: the
  // wrong trade under an address-space limit.
  if (!transparent_huge_pages_on() || address_space_limited()) return;
  const std::string saved = caller ? std::string("1:") + caller : std::string("0");
  const std::string tunables = caller && *caller ? std::string(caller) + ":" + kTunables : std::string(kTunables);
  setenv(kMark, saved.c_str(), 1);
  setenv("GLIBC_TUNABLES", tunables.c_str(), 1);
  execv("/proc/self/exe", argv);
  // Still here: go on as we are, with the caller's environment.
  if (caller) setenv("GLIBC_TUNABLES", caller, 1);
  else unsetenv("GLIBC_TUNABLES");
  unsetenv(kMark);
}

bool is_light_command(const char* name) {
  for (const char* light : {"info", "filters", "plan"})
    if (std::strcmp(name, light) == 0) return true;
  return false;
}

}  // namespace lw::cli
