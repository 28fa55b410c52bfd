#include "tools/mesh/surface_mesh.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <utility>

#include <Eigen/Dense>

namespace haystack::tools::mesh {

namespace {}  // namespace

SurfaceMesh icosphere(int levels) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec3> p = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (Vec3& v : p) v.normalize();
  std::vector<Tri> tris = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                           {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                           {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                           {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<std::size_t, std::size_t>, std::size_t> middle;
    auto mid = [&](std::size_t a, std::size_t b) {
      const auto key = std::minmax(a, b);
      auto [it, added] = middle.emplace(key, p.size());
      if (added) p.push_back((p[a] + p[b]).normalized());
      return it->second;
    };
    std::vector<Tri> next;
    for (const auto& f : tris) {
      const std::size_t a = mid(f[0], f[1]), b = mid(f[1], f[2]), c = mid(f[2], f[0]);
      next.insert(next.end(), {{f[0], a, c}, {f[1], b, a}, {f[2], c, b}, {a, b, c}});
    }
    tris = std::move(next);
  }
  SurfaceMesh out;
  for (const Vec3& v : p) out.points.push_back({v.x(), v.y(), v.z()});
  for (auto f : tris) {
    const Vec3 n = (p[f[1]] - p[f[0]]).cross(p[f[2]] - p[f[0]]);
    if (n.dot(p[f[0]] + p[f[1]] + p[f[2]]) < 0) std::swap(f[1], f[2]);
    out.triangles.push_back(f);
  }
  return out;
}

double enclosedVolume(const SurfaceMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles)
    v += m.points[t[0]].dot(m.points[t[1]].cross(m.points[t[2]])) / 6;
  return v;
}

double windingNumber(const SurfaceMesh& m, const Vec3& p) {
  const Vec3 x = p;
  double total = 0;
  for (const auto& t : m.triangles) {
    const Vec3 a = m.points[t[0]] - x, b = m.points[t[1]] - x, c = m.points[t[2]] - x;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double numerator = a.dot(b.cross(c));
    const double denominator = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    total += 2 * std::atan2(numerator, denominator);  // the triangle's solid angle, signed
  }
  return total / (4 * std::numbers::pi);
}

}  // namespace haystack::tools::mesh
