// libpng prints its errors and warnings to stderr unless given handlers, and
// Debian's OpenImageIO 2.4 gives none: a truncated PNG would print libpng's
// own 3-4 lines before Lenswave's one. This part of liblenswave_oiio.so
// wraps png_create_read_struct, png_create_write_struct and png_set_error_fn
// (OpenImageIO, loaded
// with this module, resolves them here first: the module precedes libpng in
// its dlopen search scope) to pass quiet handlers that keep the last message
// for the error line (last_png_message).
#include <dlfcn.h>
#include <png.h>

#include <map>
#include <mutex>
#include <string>

#include "io/quiet_png.h"

namespace lw {
namespace {

thread_local std::string g_message;

// The error handler a library gave, by its error pointer (OpenImageIO passes
// its ImageInput): OpenImageIO's records the message and returns, and
// libpng then prints it (png_default_error) before jumping. quiet_error
// calls it, then jumps itself.
std::mutex g_mutex;
std::map<png_voidp, png_error_ptr> g_handlers;

void quiet_error(png_structp png, png_const_charp message) {
  g_message = message ? message : "";
  png_error_ptr theirs = nullptr;
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    const auto it = g_handlers.find(png_get_error_ptr(png));
    if (it != g_handlers.end()) theirs = it->second;
  }
  if (theirs) theirs(png, message);
  png_longjmp(png, 1);  // what libpng's default handler does after printing
}

void quiet_warning(png_structp, png_const_charp message) {
  if (g_message.empty() && message) g_message = message;
}

// Keeps `theirs` for `error_ptr`; the handler to give libpng instead.
png_error_ptr quiet(png_voidp error_ptr, png_error_ptr theirs) {
  if (theirs != quiet_error) {
    std::lock_guard<std::mutex> lock(g_mutex);
    g_handlers[error_ptr] = theirs;
  }
  return quiet_error;
}

template <class F>
F real(const char* name) {
  return reinterpret_cast<F>(dlsym(RTLD_NEXT, name));
}

}  // namespace

std::string take_png_message() {
  std::string m;
  m.swap(g_message);
  return m;
}

}  // namespace lw

extern "C" {

__attribute__((visibility("default"))) png_structp png_create_read_struct(png_const_charp version, png_voidp error_ptr, png_error_ptr error_fn,
                                   png_error_ptr warn_fn) {
  using F = png_structp (*)(png_const_charp, png_voidp, png_error_ptr, png_error_ptr);
  static const F next = lw::real<F>("png_create_read_struct");
  (void)warn_fn;
  return next(version, error_ptr, lw::quiet(error_ptr, error_fn), lw::quiet_warning);
}

__attribute__((visibility("default"))) void png_set_error_fn(png_structrp png, png_voidp error_ptr, png_error_ptr error_fn,
                                                            png_error_ptr warn_fn) {
  using F = void (*)(png_structrp, png_voidp, png_error_ptr, png_error_ptr);
  static const F next = lw::real<F>("png_set_error_fn");
  (void)warn_fn;  // OpenImageIO's is a no-op
  next(png, error_ptr, lw::quiet(error_ptr, error_fn), lw::quiet_warning);
}

__attribute__((visibility("default"))) png_structp png_create_write_struct(png_const_charp version, png_voidp error_ptr, png_error_ptr error_fn,
                                    png_error_ptr warn_fn) {
  using F = png_structp (*)(png_const_charp, png_voidp, png_error_ptr, png_error_ptr);
  static const F next = lw::real<F>("png_create_write_struct");
  (void)warn_fn;
  return next(version, error_ptr, lw::quiet(error_ptr, error_fn), lw::quiet_warning);
}
}
