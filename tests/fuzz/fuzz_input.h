// The image, contour and curve readers take paths (stores take a memory
// byte source: fuzz_store.cpp): a fuzz input becomes a file in a
// memory-backed folder (/dev/shm where there is one), one per process,
// overwritten by each input and removed at exit.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

namespace lw::fuzz {

// Writes the bytes to "<folder>/input.<extension>" and returns that path.
std::string write_input(const uint8_t* data, size_t size, const std::string& extension);

// Runs `f`, swallowing the refusals a reader is meant to give (IoError,
// WaveletError, CodecError, std::invalid_argument); every other exception
// escapes and is a finding.
void expect_refusal_or_success(const std::function<void()>& f);

}  // namespace lw::fuzz
