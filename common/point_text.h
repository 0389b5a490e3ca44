// Lines of "x y" point text, shared by the contour and curve readers: '#'
// starts a comment, a line is blank, a point, or (contour files) a keyword
// with one number ("z 1.5").
#pragma once
#include <string>

namespace lw {

struct PointTextLine {
  enum Kind { kBlank, kPoint, kKeyword } kind = kBlank;
  double x = 0, y = 0;  // kPoint
  double value = 0;     // kKeyword
};

// `keyword` (or nullptr) is the one word allowed before a number. A point
// line is exactly two numbers, a keyword line the keyword and one. Throws
// IoError(path, "line N: ...") for anything else: extra tokens, words, NaN
// and Inf.
PointTextLine parse_point_line(std::string line, const std::string& path, int lineno, const char* keyword = nullptr);

}  // namespace lw
