#include "tiling/contour_io.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>

#include <nlohmann/json.hpp>

#include "common/atomic_file.h"
#include "common/io_error.h"
#include "common/point_text.h"
#include "tiling/polygon_cap.h"

namespace lw {
namespace {

double cross(const tiling::Point2& o, const tiling::Point2& a, const tiling::Point2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

bool segments_cross(const tiling::Point2& a, const tiling::Point2& b, const tiling::Point2& c, const tiling::Point2& d) {
  const double d1 = cross(a, b, c), d2 = cross(a, b, d), d3 = cross(c, d, a), d4 = cross(c, d, b);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

// Proper crossings of non-adjacent edges; a sweep over edges sorted by their
// left end, so only edges whose x ranges overlap are compared.
int self_intersection(const std::vector<tiling::Point2>& p) {
  const int n = static_cast<int>(p.size());
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  const auto lo = [&](int e) { return std::min(p[e].x, p[(e + 1) % n].x); };
  const auto hi = [&](int e) { return std::max(p[e].x, p[(e + 1) % n].x); };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return lo(a) < lo(b); });
  for (int a = 0; a < n; ++a) {
    const int i = order[a];
    for (int b = a + 1; b < n && lo(order[b]) <= hi(i); ++b) {
      const int j = order[b];
      if ((i + 1) % n == j || (j + 1) % n == i) continue;  // neighbours share an end
      if (segments_cross(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n])) return std::min(i, j);
    }
  }
  return -1;
}

// What every contour must be, however it was read.
void check_contour(const std::string& path, int index, const std::string& where, const tiling::Contour& c) {
  if (c.points.size() < 3)
    throw IoError(path, "contour " + std::to_string(index + 1) + where + " has " + std::to_string(c.points.size()) +
                            " points; a contour needs at least 3");
  const int bad = self_intersection(c.points);
  if (bad >= 0)
    throw IoError(path, "contour " + std::to_string(index + 1) + " intersects itself (edge " + std::to_string(bad + 1) + ")");
}

std::vector<tiling::Contour> read_json_contours(const std::string& path, std::ifstream& in, int first_index) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw IoError(path, std::string("not valid JSON: ") + e.what());
  }
  const nlohmann::json& list = doc.is_object() && doc.contains("contours") ? doc["contours"] : doc;
  if (!list.is_array()) throw IoError(path, "expected {\"contours\": [...]} or an array of contours");
  std::vector<tiling::Contour> out;
  for (const nlohmann::json& item : list) {
    const int index = static_cast<int>(out.size());
    const std::string name = "contour " + std::to_string(index + 1);
    tiling::Contour c;
    c.z = first_index + index;
    const nlohmann::json* pts = &item;
    if (item.is_object()) {
      if (item.contains("z")) {
        if (!item["z"].is_number() || !std::isfinite(item["z"].get<double>())) throw IoError(path, name + ": bad z");
        c.z = item["z"].get<double>();
      }
      if (!item.contains("points")) throw IoError(path, name + ": no \"points\"");
      pts = &item["points"];
    }
    if (!pts->is_array()) throw IoError(path, name + ": points must be an array of [x, y]");
    for (const nlohmann::json& pt : *pts) {
      if (!pt.is_array() || pt.size() != 2 || !pt[0].is_number() || !pt[1].is_number())
        throw IoError(path, name + ": every point must be [x, y] with two numbers");
      const tiling::Point2 v{pt[0].get<double>(), pt[1].get<double>()};
      if (!std::isfinite(v.x) || !std::isfinite(v.y)) throw IoError(path, name + ": points must be finite numbers");
      c.points.push_back(v);
    }
    check_contour(path, index, "", c);
    out.push_back(std::move(c));
  }
  if (out.empty()) throw IoError(path, "no contour in this file");
  return out;
}

}  // namespace

std::vector<tiling::Contour> read_contours(const std::string& path, int first_index) {
  std::ifstream in(path);
  if (!in) throw IoError(path, std::string("cannot open: ") + std::strerror(errno));
  if (lower_extension(path) == "json") return read_json_contours(path, in, first_index);
  std::vector<tiling::Contour> out;
  tiling::Contour cur;
  bool have_z = false;
  const auto finish = [&](int line) {
    if (cur.points.empty()) return;
    if (!have_z) cur.z = static_cast<double>(first_index) + static_cast<double>(out.size());
    check_contour(path, static_cast<int>(out.size()), " (ending at line " + std::to_string(line) + ")", cur);
    out.push_back(cur);
    cur = {};
    have_z = false;
  };
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    const PointTextLine l = parse_point_line(line, path, ++lineno, "z");
    if (l.kind == PointTextLine::kBlank) {
      finish(lineno);
    } else if (l.kind == PointTextLine::kKeyword) {
      finish(lineno);
      cur.z = l.value;
      have_z = true;
    } else {
      cur.points.push_back({l.x, l.y});
    }
  }
  finish(lineno);
  if (out.empty()) throw IoError(path, "no contour in this file");
  return out;
}

int append_band(const tiling::Contour& p, const tiling::Contour& q, const tiling::Band& band, Mesh* mesh, int p_first) {
  const int m = static_cast<int>(p.points.size()), n = static_cast<int>(q.points.size());
  if (p_first < 0) {
    p_first = static_cast<int>(mesh->vertices.size());
    for (const auto& pt : p.points) mesh->vertices.push_back({pt.x, pt.y, p.z});
  }
  const int q_first = static_cast<int>(mesh->vertices.size());
  for (const auto& pt : q.points) mesh->vertices.push_back({pt.x, pt.y, q.z});
  for (const tiling::BandTriangle& t : band.triangles) {
    const int a = p_first + t.p, b = q_first + t.q;
    if (t.advance_p) mesh->triangles.push_back({a, p_first + (t.p + 1) % m, b});
    else mesh->triangles.push_back({a, q_first + (t.q + 1) % n, b});
  }
  return q_first;
}

void append_cap(const tiling::Contour& c, int first, bool facing_up, Mesh* mesh) {
  for (const auto& t : tiling::triangulate_polygon(c.points)) {
    if (facing_up) mesh->triangles.push_back({first + t[0], first + t[1], first + t[2]});
    else mesh->triangles.push_back({first + t[0], first + t[2], first + t[1]});
  }
}

void check_contours_output(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext != "txt" && ext != "json") throw IoError(path, "contour format by extension: .txt or .json");
}

void write_contours(const std::string& path, const std::vector<tiling::Contour>& contours) {
  check_contours_output(path);
  write_stream_atomically(path, [&](std::ostream& out) {
    out.precision(10);
    if (lower_extension(path) == "json") {
      nlohmann::json list = nlohmann::json::array();
      for (const tiling::Contour& c : contours) {
        nlohmann::json pts = nlohmann::json::array();
        for (const auto& p : c.points) pts.push_back({p.x, p.y});
        list.push_back({{"z", c.z}, {"points", pts}});
      }
      out << nlohmann::json{{"contours", list}}.dump() << "\n";
    } else {
      out << "# Lenswave contours: \"z VALUE\" then one \"x y\" per line; a blank line ends a contour\n";
      for (const tiling::Contour& c : contours) {
        out << "z " << c.z << "\n";
        for (const auto& p : c.points) out << p.x << " " << p.y << "\n";
        out << "\n";
      }
    }
  });
}

void check_mesh_output(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext != "obj" && ext != "ply" && ext != "stl") throw IoError(path, "mesh format by extension: .obj, .ply or .stl");
}

void write_mesh(const std::string& path, const Mesh& mesh) {
  check_mesh_output(path);
  const std::string ext = lower_extension(path);
  write_stream_atomically(path, [&](std::ostream& out) {
    if (ext == "obj") {
      out << "# Lenswave tiling\n";
      for (const auto& v : mesh.vertices) out << "v " << v[0] << " " << v[1] << " " << v[2] << "\n";
      for (const auto& t : mesh.triangles) out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
    } else if (ext == "ply") {
      out << "ply\nformat ascii 1.0\nelement vertex " << mesh.vertices.size()
          << "\nproperty double x\nproperty double y\nproperty double z\nelement face " << mesh.triangles.size()
          << "\nproperty list uchar int vertex_indices\nend_header\n";
      for (const auto& v : mesh.vertices) out << v[0] << " " << v[1] << " " << v[2] << "\n";
      for (const auto& t : mesh.triangles) out << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
    } else {
      char header[80] = "Lenswave tiling";
      out.write(header, 80);
      const uint32_t count = static_cast<uint32_t>(mesh.triangles.size());
      out.write(reinterpret_cast<const char*>(&count), 4);
      for (const auto& t : mesh.triangles) {
        const auto& a = mesh.vertices[t[0]];
        const auto& b = mesh.vertices[t[1]];
        const auto& c = mesh.vertices[t[2]];
        const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        double nrm[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
        const double len = std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
        float rec[12];
        for (int k = 0; k < 3; ++k) rec[k] = static_cast<float>(len > 0 ? nrm[k] / len : 0);
        for (int k = 0; k < 3; ++k)
          rec[3 + k] = static_cast<float>(a[k]), rec[6 + k] = static_cast<float>(b[k]),
                  rec[9 + k] = static_cast<float>(c[k]);
        out.write(reinterpret_cast<const char*>(rec), sizeof rec);
        const uint16_t attr = 0;
        out.write(reinterpret_cast<const char*>(&attr), 2);
      }
    }
  });
}

}  // namespace lw
