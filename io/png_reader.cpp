// Loads liblenswave_png.so on the first PNG (see io/png_reader.h for why).
#include "io/png_reader.h"

#include <cstdio>
#include <cstring>
#include <mutex>

#include "io/module_loader.h"

#ifndef LENSWAVE_PNG_MODULE_BUILD_PATH
#define LENSWAVE_PNG_MODULE_BUILD_PATH ""
#endif

namespace lw {
namespace {

bool png_signature(const std::string& path) {
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;  // open_image_file names the reason (OIIO's open fails the same way)
  unsigned char b[8] = {};
  const bool ok = std::fread(b, 1, 8, f) == 8 && std::memcmp(b, kSignature, 8) == 0;
  std::fclose(f);
  return ok;
}

const PngOpener& png_opener() {
  static std::mutex m;
  static const PngOpener* opener = nullptr;  // a failed load is retried next time
  std::lock_guard<std::mutex> lock(m);
  if (!opener) {
    using Entry = const PngOpener* (*)();
    auto entry = reinterpret_cast<Entry>(load_module_entry("liblenswave_png.so", "LENSWAVE_PNG_MODULE",
                                                           LENSWAVE_PNG_MODULE_BUILD_PATH, "lenswave_png_opener",
                                                           "libpng", "reading PNG images"));
    opener = entry();
  }
  return *opener;
}

}  // namespace

std::unique_ptr<ImageFileReader> open_png_file(const std::string& path) {
  if (!png_signature(path)) return nullptr;
  return png_opener().open(path);
}

}  // namespace lw
