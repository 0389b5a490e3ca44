#include "cli/arguments.h"

#include <charconv>
#include <cmath>
#include <cstdlib>

namespace lw::cli {

CLI::Validator finite_range(double lo, double hi) {
  const std::string range = "a number within " + CLI::detail::to_string(lo) + ".." + CLI::detail::to_string(hi);
  return CLI::Validator(
      [=](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (s.empty() || *end != '\0' || !std::isfinite(v) || v < lo || v > hi) return "wants " + range + ", got '" + s + "'";
        return {};
      },
      range);
}

bool parse_pair(const std::string& s, int* x, int* y) {
  const size_t comma = s.find(',');
  if (comma == std::string::npos) return false;
  const char* b = s.data();
  const char* e = s.data() + s.size();
  auto a = std::from_chars(b, b + comma, *x);
  if (a.ec != std::errc() || a.ptr != b + comma) return false;
  auto c = std::from_chars(b + comma + 1, e, *y);
  return c.ec == std::errc() && c.ptr == e;
}

std::string one_line_usage_error(const std::string& command, const CLI::Error& e) {
  std::string what = e.what();
  for (char& ch : what)
    if (ch == '\n') ch = ' ';
  while (!what.empty() && what.back() == ' ') what.pop_back();
  const std::string cmd = command.empty() ? "" : command + " ";
  return "lenswave: " + (command.empty() ? std::string() : command + ": ") + what + " (see 'lenswave " + cmd + "--help')";
}

}  // namespace lw::cli
