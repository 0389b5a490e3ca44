// The libFuzzer entry point of one target; LENSWAVE_FUZZ_TARGET names its
// function (tests/fuzz/CMakeLists.txt builds one program per target).
#include "tests/fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return lw::fuzz::LENSWAVE_FUZZ_TARGET(data, size);
}
