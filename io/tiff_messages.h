// libtiff's messages, kept per file (TIFFOpenOptions) instead of printed:
// the first error becomes the IoError's reason; warnings are dropped.
// Shared by io/tiff_reader.cpp and io/tiff_row_sink.cpp.
#pragma once
#include <tiffio.h>

#include <cstdarg>
#include <cstdio>
#include <string>

namespace lw {

// TIFFOpenOptionsSetErrorHandlerExtR's handler; `user` is a std::string*.
inline int keep_first_tiff_error(TIFF*, void* user, const char* module, const char* fmt, va_list ap) {
  auto* why = static_cast<std::string*>(user);
  if (!why->empty()) return 1;
  char buf[512];
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  *why = module && *module ? std::string(module) + ": " + buf : std::string(buf);
  return 1;
}
inline int drop_tiff_warning(TIFF*, void*, const char*, const char*, va_list) { return 1; }

}  // namespace lw
