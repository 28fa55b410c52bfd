#pragma once

// Closed and open triangle surfaces for the tests of the surface mesher and the wall's shell,
// and the reading of the datasets' surface files into SurfaceMesh.

#include <array>
#include <cmath>
#include <cstddef>
#include <map>
#include <numbers>
#include <utility>
#include <vector>

#include "tests/mesh/mesh_checks.h"
#include "tools/mesh/rib_mesh.h"

namespace haystack::testing {

using tools::mesh::SurfaceMesh;
using tools::mesh::Tri;

/// An icosahedron subdivided `level` times, projected onto the ellipsoid of semi-axes `axes`
/// (m) centred at `centre`; normals outward. 20 · 4^level triangles.
inline SurfaceMesh ellipsoidSurface(int level, std::array<double, 3> axes,
                                    std::array<double, 3> centre = {0, 0, 0}) {
  const double g = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec3> p = {{-1, g, 0},  {1, g, 0},  {-1, -g, 0}, {1, -g, 0}, {0, -1, g},  {0, 1, g},
                         {0, -1, -g}, {0, 1, -g}, {g, 0, -1},  {g, 0, 1},  {-g, 0, -1}, {-g, 0, 1}};
  std::vector<Tri> t = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                        {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                        {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                        {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<std::size_t, std::size_t>, std::size_t> middle;
    auto mid = [&](std::size_t a, std::size_t b) {
      auto [it, inserted] = middle.try_emplace({std::min(a, b), std::max(a, b)}, p.size());
      if (inserted) p.push_back((p[a] + p[b]) / 2);
      return it->second;
    };
    std::vector<Tri> finer;
    for (const Tri& f : t) {
      const std::size_t ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      finer.insert(finer.end(), {{f[0], ab, ca}, {f[1], bc, ab}, {f[2], ca, bc}, {ab, bc, ca}});
    }
    t = std::move(finer);
  }
  SurfaceMesh s;
  for (const Vec3& q : p) {
    const Vec3 u = q.normalized();
    s.points.push_back(
        {centre[0] + axes[0] * u.x(), centre[1] + axes[1] * u.y(), centre[2] + axes[2] * u.z()});
  }
  s.triangles = t;
  return s;
}

/// An open tube of `radius` (m) about the line through `centre` along x, from x = centre.x -
/// length / 2 to centre.x + length / 2, `around` × `along` quads split in two; both ends open
/// (two boundary loops); normals away from the axis.
inline SurfaceMesh tubeSurface(double radius, double length, int around, int along,
                               std::array<double, 3> centre = {0, 0, 0}) {
  SurfaceMesh s;
  for (int j = 0; j <= along; ++j)
    for (int i = 0; i < around; ++i) {
      const double angle = 2 * std::numbers::pi * i / around;
      s.points.push_back({centre[0] - length / 2 + length * j / along,
                          centre[1] + radius * std::cos(angle),
                          centre[2] + radius * std::sin(angle)});
    }
  auto v = [&](int i, int j) { return std::size_t(j) * around + (i % around); };
  for (int j = 0; j < along; ++j)
    for (int i = 0; i < around; ++i) {
      s.triangles.push_back({v(i, j), v(i + 1, j), v(i, j + 1)});
      s.triangles.push_back({v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)});
    }
  return s;
}

/// The same surface with every triangle reversed.
inline SurfaceMesh reversed(SurfaceMesh s) {
  for (Tri& t : s.triangles) std::swap(t[1], t[2]);
  return s;
}

/// The triangles of a topology as a SurfaceMesh.
inline SurfaceMesh surfaceOf(const components::TopologyContainer& topology) {
  SurfaceMesh s;
  for (const Vec3& p : topology.positions()) s.points.push_back({p.x(), p.y(), p.z()});
  for (const Triangle& t : topology.triangles()) s.triangles.push_back({t[0], t[1], t[2]});
  return s;
}

/// True when every edge has exactly two triangles that run it in opposite directions.
inline bool closedAndConsistent(const std::vector<Tri>& triangles) {
  std::map<std::pair<std::size_t, std::size_t>, int> directed;
  for (const Tri& t : triangles)
    for (int j = 0; j < 3; ++j) ++directed[{t[j], t[(j + 1) % 3]}];
  for (const auto& [edge, count] : directed)
    if (count != 1 || !directed.count({edge.second, edge.first})) return false;
  return true;
}

}  // namespace haystack::testing
