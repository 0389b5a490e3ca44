#include "cli/address_space_limit.h"

#include <malloc.h>
#include <pthread.h>
#include <sys/resource.h>

#include <algorithm>

namespace lw::cli {

namespace {
// The pools' jobs keep no large arrays on the stack (codec, transform,
// OpenEXR's coders); 1 MiB is Windows' default for every thread.
constexpr size_t kLimitedThreadStack = size_t{1} << 20;
// What glibc reserves for each arena past the main one (HEAP_MAX_SIZE).
constexpr rlim_t kArenaReservation = rlim_t{64} << 20;

void use_small_thread_stacks() {
  pthread_attr_t attr;
  if (pthread_getattr_default_np(&attr) != 0) return;
  size_t stack = 0;
  if (pthread_attr_getstacksize(&attr, &stack) == 0 && stack > kLimitedThreadStack &&
      pthread_attr_setstacksize(&attr, kLimitedThreadStack) == 0)
    pthread_setattr_default_np(&attr);
  pthread_attr_destroy(&attr);
}
}  // namespace

bool address_space_limited() {
  rlimit r{};
  return getrlimit(RLIMIT_AS, &r) == 0 && r.rlim_cur != RLIM_INFINITY;
}

void fit_to_address_space_limit() {
  rlimit r{};
  if (getrlimit(RLIMIT_AS, &r) != 0 || r.rlim_cur == RLIM_INFINITY) return;
  use_small_thread_stacks();
  const rlim_t arenas = std::max<rlim_t>(1, r.rlim_cur / 4 / kArenaReservation);
  mallopt(M_ARENA_MAX, static_cast<int>(std::min<rlim_t>(arenas, 1024)));
}

}  // namespace lw::cli
