#include "common/point_text.h"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "common/io_error.h"

namespace lw {
namespace {

// The whole token as a finite number (strtod's syntax), or false.
bool finite_number(const std::string& token, double* v) {
  char* end = nullptr;
  *v = std::strtod(token.c_str(), &end);
  return end != token.c_str() && *end == '\0' && std::isfinite(*v);
}

}  // namespace

PointTextLine parse_point_line(std::string line, const std::string& path, int lineno, const char* keyword) {
  const size_t hash = line.find('#');
  if (hash != std::string::npos) line.resize(hash);
  std::istringstream s(line);
  std::vector<std::string> tokens;
  for (std::string t; s >> t;) tokens.push_back(t);
  PointTextLine r;
  if (tokens.empty()) return r;
  const std::string where = "line " + std::to_string(lineno) + ": ";
  if (keyword && tokens[0] == keyword) {
    if (tokens.size() != 2 || !finite_number(tokens[1], &r.value))
      throw IoError(path, where + "expected \"" + keyword + " VALUE\" (one finite number)");
    r.kind = PointTextLine::kKeyword;
    return r;
  }
  // Exactly two numbers: a third token is a mistake, not a comment.
  if (tokens.size() != 2)
    throw IoError(path, where + "expected \"x y\" (two finite numbers), got " + std::to_string(tokens.size()) +
                            (tokens.size() == 1 ? " value" : " values"));
  if (!finite_number(tokens[0], &r.x) || !finite_number(tokens[1], &r.y))
    throw IoError(path, where + "expected \"x y\" (finite numbers)");
  r.kind = PointTextLine::kPoint;
  return r;
}

}  // namespace lw
