// io/'s errors: the core's message with the file in front.
#pragma once
#include <stdexcept>
#include <string>

namespace lw {

// what() reads "<path>: <reason>".
class IoError : public std::runtime_error {
 public:
  IoError(const std::string& path, const std::string& reason) : std::runtime_error(path + ": " + reason) {}
};

}  // namespace lw
