#include "io/point_text.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "io/io_error.h"

namespace lw {

PointTextLine parse_point_line(std::string line, const std::string& path, int lineno, const char* keyword) {
  const size_t hash = line.find('#');
  if (hash != std::string::npos) line.resize(hash);
  std::istringstream s(line);
  std::string first;
  PointTextLine r;
  if (!(s >> first)) return r;
  const std::string where = "line " + std::to_string(lineno) + ": ";
  if (keyword && first == keyword) {
    if (!(s >> r.value) || !std::isfinite(r.value)) throw IoError(path, where + "bad " + keyword);
    r.kind = PointTextLine::kKeyword;
    return r;
  }
  char* end = nullptr;
  r.x = std::strtod(first.c_str(), &end);
  if (*end != '\0' || !(s >> r.y) || !std::isfinite(r.x) || !std::isfinite(r.y))
    throw IoError(path, where + "expected \"x y\" (finite numbers)");
  r.kind = PointTextLine::kPoint;
  return r;
}

}  // namespace lw
