#include "tools/mesh/tet_mesh.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>

namespace haystack::tools::mesh {

namespace {

Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

// Faces opposite each vertex, outward for a positively oriented tetrahedron (SOFA's order).
constexpr std::array<std::array<int, 3>, 4> kFaces = {{{1, 2, 3}, {0, 3, 2}, {1, 3, 0}, {0, 2, 1}}};

}  // namespace

double signedVolume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return dot(cross(sub(b, a), sub(c, a)), sub(d, a)) / 6.0;
}

double radiusRatio(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const double volume = std::abs(signedVolume(a, b, c, d));
  if (volume <= 0) return 0;
  const std::array<Vec3, 4> p = {a, b, c, d};
  double area = 0;
  for (const auto& f : kFaces)
    area += 0.5 * norm(cross(sub(p[f[1]], p[f[0]]), sub(p[f[2]], p[f[0]])));
  const double r_in = 3 * volume / area;
  // Circumradius from the products of opposite edge lengths (Crelle's formula).
  const double x = norm(sub(a, b)) * norm(sub(c, d));
  const double y = norm(sub(a, c)) * norm(sub(b, d));
  const double z = norm(sub(a, d)) * norm(sub(b, c));
  const double product = (x + y + z) * (x + y - z) * (x - y + z) * (-x + y + z);
  const double r_circ = std::sqrt(std::max(product, 0.0)) / (24 * volume);
  return r_circ > 0 ? 3 * r_in / r_circ : 0;
}

std::array<double, 2> dihedralRange(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const std::array<Vec3, 4> p = {a, b, c, d};
  std::array<Vec3, 4> n;
  for (int k = 0; k < 4; ++k) {
    const auto& f = kFaces[k];
    n[k] = cross(sub(p[f[1]], p[f[0]]), sub(p[f[2]], p[f[0]]));
  }
  double lo = 180, hi = 0;
  for (int k = 0; k < 4; ++k)
    for (int l = k + 1; l < 4; ++l) {
      const double denominator = norm(n[k]) * norm(n[l]);
      const double cosine =
          denominator > 0 ? std::clamp(dot(n[k], n[l]) / denominator, -1.0, 1.0) : 1.0;
      // The interior angle between two faces is pi minus the angle of their outward normals.
      const double angle = 180.0 - std::acos(cosine) * 180.0 / std::numbers::pi;
      lo = std::min(lo, angle);
      hi = std::max(hi, angle);
    }
  return {lo, hi};
}

MeshQuality computeQuality(const TetMesh& mesh) {
  MeshQuality q;
  q.min_radius_ratio = std::numeric_limits<double>::infinity();
  q.min_dihedral_deg = 180;
  q.min = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
           std::numeric_limits<double>::infinity()};
  q.max = {-q.min[0], -q.min[1], -q.min[2]};
  for (const Vec3& p : mesh.points)
    for (int k = 0; k < 3; ++k) {
      q.min[k] = std::min(q.min[k], p[k]);
      q.max[k] = std::max(q.max[k], p[k]);
    }
  double sum = 0;
  for (const Tet& t : mesh.tets) {
    const Vec3 &a = mesh.points[t[0]], &b = mesh.points[t[1]], &c = mesh.points[t[2]],
               &d = mesh.points[t[3]];
    const double volume = signedVolume(a, b, c, d);
    q.volume += volume;
    if (volume <= 0) ++q.inverted;
    const double rho = radiusRatio(a, b, c, d);
    q.min_radius_ratio = std::min(q.min_radius_ratio, rho);
    sum += rho;
    const auto range = dihedralRange(a, b, c, d);
    q.min_dihedral_deg = std::min(q.min_dihedral_deg, range[0]);
    q.max_dihedral_deg = std::max(q.max_dihedral_deg, range[1]);
  }
  if (mesh.tets.empty()) q.min_radius_ratio = 0;
  q.mean_radius_ratio = mesh.tets.empty() ? 0 : sum / mesh.tets.size();
  return q;
}

std::vector<Tri> boundaryTriangles(const TetMesh& mesh) {
  // Key: the sorted face; value: the face as oriented in its first tetrahedron, and a count.
  std::map<std::array<std::size_t, 3>, std::pair<Tri, int>> faces;
  std::vector<std::array<std::size_t, 3>> order;
  for (const Tet& t : mesh.tets) {
    for (const auto& f : kFaces) {
      const Tri face = {t[f[0]], t[f[1]], t[f[2]]};
      std::array<std::size_t, 3> key = face;
      std::sort(key.begin(), key.end());
      auto [it, inserted] = faces.try_emplace(key, face, 0);
      if (inserted) order.push_back(key);
      ++it->second.second;
    }
  }
  std::vector<Tri> out;
  for (const auto& key : order) {
    const auto& [face, count] = faces.at(key);
    if (count == 1) out.push_back(face);
  }
  return out;
}

std::size_t peelBoundarySlivers(TetMesh& mesh) {
  auto key = [](std::size_t a, std::size_t b, std::size_t c) {
    std::array<std::size_t, 3> k = {a, b, c};
    std::sort(k.begin(), k.end());
    return k;
  };
  std::map<std::array<std::size_t, 3>, int> face_count;
  for (const Tet& t : mesh.tets)
    for (const auto& f : kFaces) ++face_count[key(t[f[0]], t[f[1]], t[f[2]])];
  std::map<std::pair<std::size_t, std::size_t>, int> boundary_edges;  // boundary faces per edge
  auto edge = [](std::size_t a, std::size_t b) {
    return std::pair{std::min(a, b), std::max(a, b)};
  };
  for (const auto& [f, count] : face_count)
    if (count == 1)
      for (int j = 0; j < 3; ++j) ++boundary_edges[edge(f[j], f[(j + 1) % 3])];
  auto normal = [](const Vec3& a, const Vec3& b, const Vec3& c) {
    return cross(sub(b, a), sub(c, a));
  };
  std::vector<Tet> kept;
  kept.reserve(mesh.tets.size());
  for (const Tet& t : mesh.tets) {
    const std::array<Vec3, 4> p = {mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]],
                                   mesh.points[t[3]]};
    std::vector<int> on_boundary;  // local faces (opposite vertex k) on the boundary
    for (int k = 0; k < 4; ++k) {
      const auto& f = kFaces[k];
      if (face_count.at(key(t[f[0]], t[f[1]], t[f[2]])) == 1) on_boundary.push_back(k);
    }
    bool peel = on_boundary.size() == 2 && radiusRatio(p[0], p[1], p[2], p[3]) < kSliverRadiusRatio;
    if (peel) {
      const auto& f = kFaces[on_boundary[0]];
      const auto& g = kFaces[on_boundary[1]];
      const Vec3 n = normal(p[f[0]], p[f[1]], p[f[2]]), m = normal(p[g[0]], p[g[1]], p[g[2]]);
      const double cosine = dot(n, m) / (norm(n) * norm(m));
      // The interior faces' common edge joins the vertices opposite the boundary faces.
      const auto opposite = edge(t[on_boundary[0]], t[on_boundary[1]]);
      peel = cosine > std::cos(kSliverFaceAngle * std::numbers::pi / 180) &&
             !boundary_edges.count(opposite);
    }
    if (!peel) {
      kept.push_back(t);
      continue;
    }
    for (int k = 0; k < 4; ++k) {
      const auto& f = kFaces[k];
      const auto face = key(t[f[0]], t[f[1]], t[f[2]]);
      const int change = face_count.at(face) == 1 ? -1 : 1;  // leaves or joins the boundary
      --face_count.at(face);
      for (int j = 0; j < 3; ++j) {
        const auto it = boundary_edges.try_emplace(edge(face[j], face[(j + 1) % 3]), 0).first;
        if ((it->second += change) == 0) boundary_edges.erase(it);
      }
    }
  }
  const std::size_t peeled = mesh.tets.size() - kept.size();
  mesh.tets = std::move(kept);
  return peeled;
}

std::size_t openEdgeCount(const std::vector<Tri>& triangles) {
  std::map<std::pair<std::size_t, std::size_t>, int> edges;
  for (const Tri& t : triangles)
    for (int j = 0; j < 3; ++j) {
      const std::size_t a = t[j], b = t[(j + 1) % 3];
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  std::size_t open = 0;
  for (const auto& [edge, count] : edges)
    if (count != 2) ++open;
  return open;
}

namespace {

bool writeMsh(const std::string& path, const std::vector<Vec3>& points,
              const std::vector<std::size_t>& node_of, int element_type, int tag,
              const std::vector<std::vector<std::size_t>>& elements, std::string& error) {
  std::ofstream out(path);
  if (!out) {
    error = "cannot write \"" + path + "\"";
    return false;
  }
  out.precision(17);
  out << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n" << points.size() << "\n";
  for (std::size_t i = 0; i < points.size(); ++i)
    out << i + 1 << ' ' << points[i][0] << ' ' << points[i][1] << ' ' << points[i][2] << '\n';
  out << "$EndNodes\n$Elements\n" << elements.size() << "\n";
  for (std::size_t e = 0; e < elements.size(); ++e) {
    out << e + 1 << ' ' << element_type << " 2 " << tag << ' ' << tag;
    for (std::size_t v : elements[e]) out << ' ' << node_of[v] + 1;
    out << '\n';
  }
  out << "$EndElements\n";
  if (!out) {
    error = "failed writing \"" + path + "\"";
    return false;
  }
  return true;
}

}  // namespace

bool writeVolumeMsh(const std::string& path, const TetMesh& mesh, std::string& error) {
  std::vector<std::size_t> identity(mesh.points.size());
  for (std::size_t i = 0; i < identity.size(); ++i) identity[i] = i;
  std::vector<std::vector<std::size_t>> elements;
  elements.reserve(mesh.tets.size());
  for (const Tet& t : mesh.tets) elements.push_back({t[0], t[1], t[2], t[3]});
  return writeMsh(path, mesh.points, identity, 4, 1, elements, error);
}

bool writeSurfaceMsh(const std::string& path, const TetMesh& mesh,
                     const std::vector<Tri>& triangles, std::string& error) {
  constexpr std::size_t kUnused = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> node_of(mesh.points.size(), kUnused);
  for (const Tri& t : triangles)
    for (std::size_t v : t) node_of[v] = 0;
  std::vector<Vec3> points;
  for (std::size_t i = 0; i < mesh.points.size(); ++i)
    if (node_of[i] != kUnused) {
      node_of[i] = points.size();
      points.push_back(mesh.points[i]);
    }
  std::vector<std::vector<std::size_t>> elements;
  elements.reserve(triangles.size());
  for (const Tri& t : triangles) elements.push_back({t[0], t[1], t[2]});
  return writeMsh(path, points, node_of, 2, 2, elements, error);
}

}  // namespace haystack::tools::mesh
