// The errors of every layer that reads files: the core's message with the
// file in front.
#pragma once
#include <stdexcept>
#include <string>

namespace lw {

// what() reads "<path>: <reason>".
class IoError : public std::runtime_error {
 public:
  IoError(const std::string& path, const std::string& reason) : std::runtime_error(path + ": " + reason) {}
};

// A readable OpenEXR file that is a plain image, not a Lenswave store: the
// callers that accept either (contours, the viewer) read it as an image, by
// type rather than by the message's wording.
class NotAStoreError : public IoError {
 public:
  using IoError::IoError;
};

}  // namespace lw
