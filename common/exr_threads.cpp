#include "common/exr_threads.h"

#include <ImfThreading.h>

#include <algorithm>
#include <thread>

namespace lw {

void use_all_cores_for_openexr() {
  static const bool sized = [] {
    Imf::setGlobalThreadCount(static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
    return true;
  }();
  (void)sized;
}

}  // namespace lw
