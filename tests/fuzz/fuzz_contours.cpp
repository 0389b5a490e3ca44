// fuzz_contours: contour text or JSON through read_contours (tile's input).
#include "tiling/contour_io.h"
#include "tests/fuzz/fuzz_input.h"
#include "tests/fuzz/fuzz_targets.h"

namespace lw::fuzz {

int fuzz_contours(const uint8_t* data, size_t size) {
  size_t i = 0;
  while (i < size && (data[i] == ' ' || data[i] == '\t' || data[i] == '\n' || data[i] == '\r')) ++i;
  const bool json = i < size && (data[i] == '{' || data[i] == '[');
  const std::string path = write_input(data, size, json ? "json" : "txt");
  expect_refusal_or_success([&] { read_contours(path); });
  return 0;
}

}  // namespace lw::fuzz
