#include "common/exr_threads.h"

#include <ImfThreading.h>

#include "wavelet/parallel.h"

namespace lw {

void use_all_cores_for_openexr() {
  static const bool sized = [] {
    Imf::setGlobalThreadCount(hardware_threads());
    return true;
  }();
  (void)sized;
}

}  // namespace lw
