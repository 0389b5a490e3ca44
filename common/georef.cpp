#include "common/georef.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>


namespace lw {

std::array<double, 2> map_coordinates(const GeoReference& g, const LevelSampling& s, double x, double y) {
  const double col = s.offset_x + x * s.scale_x, row = s.offset_y + y * s.scale_y;
  const auto& t = g.transform;
  return {t[0] + col * t[1] + row * t[2], t[3] + col * t[4] + row * t[5]};
}

GeoReference level_window_georef(const GeoReference& g, const LevelSampling& s, long long x0, long long y0) {
  GeoReference out = g;
  const auto corner = map_coordinates(g, s, static_cast<double>(x0), static_cast<double>(y0));
  const auto& t = g.transform;
  out.transform = {corner[0], t[1] * s.scale_x, t[2] * s.scale_y, corner[1], t[4] * s.scale_x, t[5] * s.scale_y};
  return out;
}

namespace {

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == ';' || c == '\\') o += '\\';
    o += c;
  }
  return o;
}

// Splits at unescaped `sep`, unescaping.
std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out(1);
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\\' && i + 1 < s.size()) out.back() += s[++i];
    else if (s[i] == sep) out.emplace_back();
    else out.back() += s[i];
  }
  return out;
}

}  // namespace

std::string format_georef(const GeoReference& g) {
  if (!g.valid) return "";
  std::string o = "transform=";
  for (int i = 0; i < 6; ++i) {
    char b[40];
    std::snprintf(b, sizeof b, "%s%.17g", i ? "," : "", g.transform[i]);
    o += b;
  }
  for (const GeoKey& k : g.keys) {
    const char kind = k.kind == GeoKey::kShort ? 's' : k.kind == GeoKey::kDouble ? 'd' : 'a';
    o += ";key=" + std::to_string(k.id) + ":" + escape(k.name) + ":" + kind + ":" + escape(k.value);
  }
  return o;
}

GeoReference parse_georef(const std::string& text) {
  GeoReference g;
  if (text.empty()) return g;
  // Split on unescaped ';' but keep escapes for the fields' own split.
  std::vector<std::string> items(1);
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\\' && i + 1 < text.size()) {
      items.back() += text[i];
      items.back() += text[++i];
    } else if (text[i] == ';') {
      items.emplace_back();
    } else {
      items.back() += text[i];
    }
  }
  bool have_transform = false;
  for (const std::string& item : items) {
    if (item.rfind("transform=", 0) == 0) {
      const std::vector<std::string> v = split(item.substr(10), ',');
      if (v.size() != 6) throw std::invalid_argument("georeferencing transform wants 6 numbers");
      for (int i = 0; i < 6; ++i) {
        char* end = nullptr;
        g.transform[i] = std::strtod(v[i].c_str(), &end);
        if (v[i].empty() || *end) throw std::invalid_argument("georeferencing transform: '" + v[i] + "' is not a number");
      }
      have_transform = true;
    } else if (item.rfind("key=", 0) == 0) {
      // ID:NAME:KIND:VALUE; the value may hold ':'.
      const std::string body = item.substr(4);
      const size_t a = body.find(':'), b = body.find(':', a + 1), c = body.find(':', b + 1);
      if (c == std::string::npos || c != b + 2) throw std::invalid_argument("georeferencing key '" + body + "' is malformed");
      GeoKey k;
      char* end = nullptr;
      const std::string id = body.substr(0, a);  // named: `end` points into it
      k.id = static_cast<int>(std::strtol(id.c_str(), &end, 10));
      if (a == 0 || *end || k.id <= 0 || k.id > 65535) throw std::invalid_argument("georeferencing key id is malformed");
      k.name = split(body.substr(a + 1, b - a - 1), '\0')[0];
      const char kind = body[b + 1];
      if (kind != 's' && kind != 'd' && kind != 'a') throw std::invalid_argument("georeferencing key kind is malformed");
      k.kind = kind == 's' ? GeoKey::kShort : kind == 'd' ? GeoKey::kDouble : GeoKey::kAscii;
      k.value = split(body.substr(c + 1), '\0')[0];
      g.keys.push_back(k);
    } else {
      throw std::invalid_argument("georeferencing: unknown item '" + item + "'");
    }
  }
  if (!have_transform) throw std::invalid_argument("georeferencing has no transform");
  g.valid = true;
  return g;
}

std::string crs_name(const GeoReference& g) {
  const auto value = [&](int id) -> std::string {
    for (const GeoKey& k : g.keys)
      if (k.id == id) return k.value;
    return "";
  };
  std::string code;
  for (int id : {3072, 2048}) {  // ProjectedCSTypeGeoKey, GeographicTypeGeoKey
    const std::string v = value(id);
    if (!v.empty() && v != "32767") {
      code = "EPSG:" + v;
      break;
    }
  }
  // A projected CRS is named by its own citation or the file's (GDAL writes
  // "WGS 84 / UTM zone 33N" there), not by its datum's ("WGS 84").
  const bool projected = !value(3072).empty();
  std::string name;
  const std::vector<int> citations = projected ? std::vector<int>{3073, 1026, 2049} : std::vector<int>{2049, 1026};
  for (int id : citations) {
    name = value(id);
    while (!name.empty() && (name.back() == '|' || name.back() == ' ')) name.pop_back();  // GeoTIFF ends ASCII values with '|'
    if (!name.empty()) break;
  }
  if (code.empty()) return name;
  return name.empty() ? code : code + " (" + name + ")";
}

}  // namespace lw
