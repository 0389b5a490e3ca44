#include "io/contour_io.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "io/atomic_file.h"
#include "io/io_error.h"

namespace lw {
namespace {

double cross(const tiling::Point2& o, const tiling::Point2& a, const tiling::Point2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

bool segments_cross(const tiling::Point2& a, const tiling::Point2& b, const tiling::Point2& c, const tiling::Point2& d) {
  const double d1 = cross(a, b, c), d2 = cross(a, b, d), d3 = cross(c, d, a), d4 = cross(c, d, b);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

// Proper crossings of non-adjacent edges (O(n^2): contours are small).
int self_intersection(const std::vector<tiling::Point2>& p) {
  const int n = static_cast<int>(p.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // neighbours through the closing edge
      if (segments_cross(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n])) return i;
    }
  return -1;
}

}  // namespace

std::vector<tiling::Contour> read_contours(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path, std::string("cannot open: ") + std::strerror(errno));
  std::vector<tiling::Contour> out;
  tiling::Contour cur;
  bool have_z = false;
  const auto finish = [&](int line) {
    if (cur.points.empty()) return;
    if (cur.points.size() < 3)
      throw IoError(path, "contour ending at line " + std::to_string(line) + " has " +
                              std::to_string(cur.points.size()) + " points; a contour needs at least 3");
    if (!have_z) cur.z = static_cast<double>(out.size());
    const int bad = self_intersection(cur.points);
    if (bad >= 0)
      throw IoError(path, "contour " + std::to_string(out.size() + 1) + " intersects itself (edge " +
                              std::to_string(bad + 1) + ")");
    out.push_back(cur);
    cur = {};
    have_z = false;
  };
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream s(line);
    std::string first;
    if (!(s >> first)) {
      finish(lineno);
      continue;
    }
    if (first == "z") {
      if (!cur.points.empty()) finish(lineno);
      if (!(s >> cur.z) || !std::isfinite(cur.z)) throw IoError(path, "line " + std::to_string(lineno) + ": bad z");
      have_z = true;
      continue;
    }
    tiling::Point2 p;
    char* end = nullptr;
    p.x = std::strtod(first.c_str(), &end);
    if (*end != '\0' || !(s >> p.y) || !std::isfinite(p.x) || !std::isfinite(p.y))
      throw IoError(path, "line " + std::to_string(lineno) + ": expected \"x y\" (finite numbers)");
    cur.points.push_back(p);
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

void write_mesh(const std::string& path, const Mesh& mesh) {
  const std::string ext = path.size() > 4 ? path.substr(path.size() - 4) : "";
  AtomicFile file(path);
  std::ofstream out(file.temp_path(), std::ios::binary);
  if (!out) throw IoError(path, std::string("cannot write: ") + std::strerror(errno));
  if (ext == ".obj") {
    out << "# Lenswave tiling\n";
    for (const auto& v : mesh.vertices) out << "v " << v[0] << " " << v[1] << " " << v[2] << "\n";
    for (const auto& t : mesh.triangles) out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  } else if (ext == ".ply") {
    out << "ply\nformat ascii 1.0\nelement vertex " << mesh.vertices.size()
        << "\nproperty double x\nproperty double y\nproperty double z\nelement face " << mesh.triangles.size()
        << "\nproperty list uchar int vertex_indices\nend_header\n";
    for (const auto& v : mesh.vertices) out << v[0] << " " << v[1] << " " << v[2] << "\n";
    for (const auto& t : mesh.triangles) out << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  } else if (ext == ".stl") {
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
      for (int k = 0; k < 3; ++k) rec[3 + k] = static_cast<float>(a[k]), rec[6 + k] = static_cast<float>(b[k]),
                                  rec[9 + k] = static_cast<float>(c[k]);
      out.write(reinterpret_cast<const char*>(rec), sizeof rec);
      const uint16_t attr = 0;
      out.write(reinterpret_cast<const char*>(&attr), 2);
    }
  } else {
    throw IoError(path, "mesh format by extension: .obj, .ply or .stl");
  }
  out.close();
  if (!out) throw IoError(path, "cannot write (disk full?)");
  file.commit();
}

}  // namespace lw
