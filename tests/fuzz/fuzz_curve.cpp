// fuzz_curve: an SVG or "x y" text curve through read_curve (curve's input).
#include <cstring>

#include "curves/curve_io.h"
#include "tests/fuzz/fuzz_input.h"
#include "tests/fuzz/fuzz_targets.h"

namespace lw::fuzz {

int fuzz_curve(const uint8_t* data, size_t size) {
  const bool svg = size > 0 && std::memchr(data, '<', size) != nullptr;
  const std::string path = write_input(data, size, svg ? "svg" : "txt");
  expect_refusal_or_success([&] {
    bool closed = false;
    read_curve(path, &closed);
  });
  return 0;
}

}  // namespace lw::fuzz
