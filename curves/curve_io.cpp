#include "curves/curve_io.h"

#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "common/atomic_file.h"
#include "common/io_error.h"
#include "common/point_text.h"

namespace lw {
namespace {

using curves::Point;

std::vector<Point> parse_path(const std::string& file, const std::string& d) {
  std::vector<Point> out;
  size_t i = 0;
  char cmd = 0;
  Point cur, start;
  const auto skip = [&] {
    while (i < d.size() && (std::isspace(static_cast<unsigned char>(d[i])) || d[i] == ',')) ++i;
  };
  const auto number = [&]() -> double {
    skip();
    const char* begin = d.c_str() + i;
    char* end = nullptr;
    const double v = std::strtod(begin, &end);
    if (end == begin) throw IoError(file, "path data: expected a number at character " + std::to_string(i + 1));
    if (!std::isfinite(v)) throw IoError(file, "path data: coordinates must be finite");
    i += end - begin;
    return v;
  };
  bool started = false, ended = false;  // one subpath: a curve is one M ... [Z]
  for (;;) {
    skip();
    if (i >= d.size()) break;
    const size_t at = i;
    if (std::isalpha(static_cast<unsigned char>(d[i]))) {
      cmd = d[i++];
      if (!std::strchr("MmLlHhVvCcZz", cmd))
        throw IoError(file, std::string("path command '") + cmd + "' is not supported (M, L, H, V, C, Z are)");
    } else if (cmd == 0) {
      throw IoError(file, ended ? "path data goes on after Z at character " + std::to_string(at + 1) +
                                      " (a curve is one subpath)"
                                : std::string("path data must start with M"));
    }
    const char lower = static_cast<char>(std::tolower(static_cast<unsigned char>(cmd)));
    if (!started && lower != 'm') throw IoError(file, "path data must start with M");
    if ((started && lower == 'm') || (ended && lower != 'z'))
      throw IoError(file, "path data has a second subpath at character " + std::to_string(at + 1) +
                              " (a curve is one subpath: one M, at most one Z at the end)");
    started = true;
    const bool rel = std::islower(static_cast<unsigned char>(cmd));
    const Point base = rel ? cur : Point{0, 0};
    switch (std::tolower(static_cast<unsigned char>(cmd))) {
      case 'm':
      case 'l': {
        const double x = number(), y = number();
        cur = {base.x + x, base.y + y};
        if (std::tolower(static_cast<unsigned char>(cmd)) == 'm') {
          start = cur;
          cmd = rel ? 'l' : 'L';  // further pairs are line-tos
        }
        out.push_back(cur);
        break;
      }
      case 'h':
        cur.x = (rel ? cur.x : 0) + number();
        out.push_back(cur);
        break;
      case 'v':
        cur.y = (rel ? cur.y : 0) + number();
        out.push_back(cur);
        break;
      case 'c': {
        Point p[3];
        for (Point& q : p) {
          const double x = number(), y = number();
          q = {base.x + x, base.y + y};
        }
        const Point p0 = cur;
        for (int s = 1; s <= 16; ++s) {  // sampled densely: the fit works on points
          const double t = s / 16.0, a = (1 - t) * (1 - t) * (1 - t), b = 3 * t * (1 - t) * (1 - t), c = 3 * t * t * (1 - t),
                       e = t * t * t;
          out.push_back({a * p0.x + b * p[0].x + c * p[1].x + e * p[2].x, a * p0.y + b * p[0].y + c * p[1].y + e * p[2].y});
        }
        cur = p[2];
        break;
      }
      case 'z':
        if (!ended) {
          cur = start;
          out.push_back(cur);
        }
        ended = true;
        cmd = 0;
        break;
    }
  }
  return out;
}

// The value of attribute `name` of the first element opening with `tag`.
bool svg_attribute(const std::string& text, const std::string& tag, const std::string& name, std::string* value) {
  size_t at = 0;
  while ((at = text.find(tag, at)) != std::string::npos) {
    const size_t end = text.find('>', at);
    const std::string element = text.substr(at, end == std::string::npos ? std::string::npos : end - at);
    at += tag.size();
    if (!element.empty() && std::isalnum(static_cast<unsigned char>(element[tag.size() < element.size() ? tag.size() : 0])))
      continue;  // <pathology>, not <path
    for (size_t k = element.find(name); k != std::string::npos; k = element.find(name, k + 1)) {
      if (k == 0 || !std::isspace(static_cast<unsigned char>(element[k - 1]))) continue;
      size_t e = k + name.size();
      while (e < element.size() && std::isspace(static_cast<unsigned char>(element[e]))) ++e;
      if (e >= element.size() || element[e] != '=') continue;
      ++e;
      while (e < element.size() && std::isspace(static_cast<unsigned char>(element[e]))) ++e;
      if (e >= element.size() || (element[e] != '"' && element[e] != '\'')) continue;
      const size_t close = element.find(element[e], e + 1);
      if (close == std::string::npos) return false;
      *value = element.substr(e + 1, close - e - 1);
      return true;
    }
  }
  return false;
}

// The <svg> element with a view box around `pts` (padded); returns the padding.
double svg_header(std::ostream& out, const std::vector<Point>& pts) {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const Point& p : pts) x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  const double pad = 0.05 * std::max(x1 - x0, y1 - y0) + 1;
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"" << x0 - pad << " " << y0 - pad << " " << x1 - x0 + 2 * pad
      << " " << y1 - y0 + 2 * pad << "\">\n";
  return pad;
}

}  // namespace

std::vector<Point> read_curve(const std::string& path, bool* closed) {
  std::ifstream in(path);
  if (!in) throw IoError(path, std::string("cannot open: ") + std::strerror(errno));
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::vector<Point> pts;
  bool is_closed = false;
  if (lower_extension(path) == "svg") {
    // Plain searches, not std::regex: libstdc++'s regex recurses per
    // character and overflows the stack on long path data.
    std::string value;
    if (svg_attribute(text, "<path", "d", &value)) {
      pts = parse_path(path, value);
      is_closed = value.find_first_of("Zz") != std::string::npos;
    } else if (svg_attribute(text, "<polyline", "points", &value)) {
      pts = parse_path(path, "M " + value);
    } else if (svg_attribute(text, "<polygon", "points", &value)) {
      pts = parse_path(path, "M " + value);
      is_closed = true;
    } else {
      throw IoError(path, "no <path d=...>, <polyline points=...> or <polygon points=...> in this SVG");
    }
  } else {
    std::istringstream s(text);
    std::string line;
    int lineno = 0;
    while (std::getline(s, line)) {
      const PointTextLine l = parse_point_line(line, path, ++lineno);
      if (l.kind == PointTextLine::kPoint) pts.push_back({l.x, l.y});
    }
  }
  // Repeated points carry no shape and break chord-length parameters.
  std::vector<Point> kept;
  for (const Point& p : pts)
    if (kept.empty() || p.x != kept.back().x || p.y != kept.back().y) kept.push_back(p);
  if (kept.size() < 2) throw IoError(path, "the curve needs at least 2 distinct points (empty path?)");
  if (kept.size() > 2 && kept.front().x == kept.back().x && kept.front().y == kept.back().y) {
    kept.pop_back();  // the closing point
    is_closed = true;
  }
  if (is_closed && kept.size() < 3) throw IoError(path, "a closed curve needs at least 3 distinct points");
  if (closed) *closed = is_closed;
  return kept;
}

void check_curve_output(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext != "svg" && ext != "txt") throw IoError(path, "curve format by extension: .svg or .txt");
}

void write_closed_curve(const std::string& path, const std::vector<Point>& v) {
  check_curve_output(path);
  write_stream_atomically(path, [&](std::ostream& out) {
    out.precision(10);
    if (lower_extension(path) != "svg") {
      for (const Point& p : v) out << p.x << " " << p.y << "\n";
      out << v.front().x << " " << v.front().y << "\n";
      return;
    }
    const double pad = svg_header(out, v);
    out << "<path fill=\"none\" stroke=\"black\" stroke-width=\"" << pad / 10 << "\" d=\"";
    for (size_t i = 0; i < v.size(); ++i) out << (i ? " L " : "M ") << v[i].x << " " << v[i].y;
    out << " Z\"/>\n</svg>\n";
  });
}

void write_curve(const std::string& path, int degree, int j, const std::vector<Point>& c) {
  check_curve_output(path);
  write_stream_atomically(path, [&](std::ostream& out) {
    out.precision(10);
    if (lower_extension(path) != "svg") {
      for (int i = 0; i <= 1000; ++i) {
        const Point p = curves::curve_point(degree, j, c, i / 1000.0);
        out << p.x << " " << p.y << "\n";
      }
    } else {
      const double pad = svg_header(out, c);
      out << "<path fill=\"none\" stroke=\"black\" stroke-width=\"" << pad / 10 << "\" d=\"";
      const int n = 1 << j;
      if (degree == 3) {
        // Each uniform span of an endpoint-interpolating cubic B-spline as a
        // Bezier segment: its Bezier points from the span's polynomial, by
        // evaluating at t = 0, 1/3, 2/3, 1 and solving the Bernstein system.
        for (int s = 0; s < n; ++s) {
          Point b[4];
          for (int k = 0; k < 4; ++k) b[k] = curves::curve_point(degree, j, c, (s + k / 3.0) / n);
          // Interpolating points at t = 0, 1/3, 2/3, 1 -> Bezier controls.
          const Point p1 = {(-5 * b[0].x + 18 * b[1].x - 9 * b[2].x + 2 * b[3].x) / 6,
                            (-5 * b[0].y + 18 * b[1].y - 9 * b[2].y + 2 * b[3].y) / 6};
          const Point p2 = {(2 * b[0].x - 9 * b[1].x + 18 * b[2].x - 5 * b[3].x) / 6,
                            (2 * b[0].y - 9 * b[1].y + 18 * b[2].y - 5 * b[3].y) / 6};
          if (s == 0) out << "M " << b[0].x << " " << b[0].y;
          out << " C " << p1.x << " " << p1.y << " " << p2.x << " " << p2.y << " " << b[3].x << " " << b[3].y;
        }
      } else {
        for (int i = 0; i <= 64 * n; ++i) {
          const Point p = curves::curve_point(degree, j, c, static_cast<double>(i) / (64 * n));
          out << (i ? " L " : "M ") << p.x << " " << p.y;
        }
      }
      out << "\"/>\n</svg>\n";
    }
  });
}

}  // namespace lw
