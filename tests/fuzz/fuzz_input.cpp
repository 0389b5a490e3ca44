#include "tests/fuzz/fuzz_input.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "codec/coefficient_codec.h"
#include "common/io_error.h"
#include "wavelet/error.h"

namespace lw::fuzz {
namespace {

std::filesystem::path folder() {
  static const std::filesystem::path dir = [] {
    std::error_code ec;
    const std::filesystem::path base = std::filesystem::is_directory("/dev/shm", ec)
                                           ? std::filesystem::path("/dev/shm")
                                           : std::filesystem::temp_directory_path();
    std::filesystem::path d = base / ("lenswave-fuzz-" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    static const std::string remove = d.string();
    std::atexit([] {
      std::error_code e;
      std::filesystem::remove_all(remove, e);
    });
    return d;
  }();
  return dir;
}

}  // namespace

std::string write_input(const uint8_t* data, size_t size, const std::string& extension) {
  const std::string path = (folder() / ("input." + extension)).string();
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || (size && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0) {
    std::perror(path.c_str());
    std::abort();  // the harness, not the reader, failed
  }
  return path;
}

void expect_refusal_or_success(const std::function<void()>& f) {
  try {
    f();
  } catch (const IoError&) {
  } catch (const WaveletError&) {
  } catch (const CodecError&) {
  } catch (const std::invalid_argument&) {
  }
}

}  // namespace lw::fuzz
