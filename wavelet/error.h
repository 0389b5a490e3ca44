// The core's one exception type and its internal-invariant check.
#pragma once
#include <stdexcept>
#include <string>

namespace lw {

// Thrown by every public operation of the core for bad arguments (unknown
// filter, too many levels, a window outside the image). `what()` reads
// "<operation>: <reason>"; io/ and the CLI add the file name in front.
class WaveletError : public std::runtime_error {
 public:
  WaveletError(const std::string& operation, const std::string& reason)
      : std::runtime_error(operation + ": " + reason), operation_(operation), reason_(reason) {}
  const std::string& operation() const { return operation_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string operation_, reason_;
};

}  // namespace lw

// Internal invariants: a failure is a bug in the core, not bad input.
#define LW_ASSERT(cond)                                                        \
  do {                                                                         \
    if (!(cond))                                                               \
      throw ::lw::WaveletError("internal", std::string("assertion failed: ") + \
                                               #cond + " at " + __FILE__ +     \
                                               ":" + std::to_string(__LINE__)); \
  } while (0)
