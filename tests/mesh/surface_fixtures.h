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

/// A latitude-longitude triangulation of the ellipsoid of semi-axes `axes` (m) centred at
/// `centre`: `stacks` bands from pole to pole (along z), `slices` around, fans at the poles (their
/// thin triangles as a CT surface may have); normals outward. 2 · slices · (stacks - 1)
/// triangles.
inline SurfaceMesh ellipsoidSurface(int stacks, int slices, Vec3 axes, Vec3 centre = Vec3::Zero()) {
  SurfaceMesh s;
  auto at = [&](double polar, double azimuth) {
    s.points.push_back({centre[0] + axes[0] * std::sin(polar) * std::cos(azimuth),
                        centre[1] + axes[1] * std::sin(polar) * std::sin(azimuth),
                        centre[2] + axes[2] * std::cos(polar)});
  };
  at(0, 0);  // north pole, vertex 0
  for (int i = 1; i < stacks; ++i)
    for (int j = 0; j < slices; ++j)
      at(std::numbers::pi * i / stacks, 2 * std::numbers::pi * j / slices);
  at(std::numbers::pi, 0);  // south pole, the last vertex
  const std::size_t south = s.points.size() - 1;
  auto ring = [&](int i, int j) { return 1 + std::size_t(i - 1) * slices + (j % slices); };
  for (int j = 0; j < slices; ++j) {
    s.triangles.push_back({0, ring(1, j), ring(1, j + 1)});
    s.triangles.push_back({south, ring(stacks - 1, j + 1), ring(stacks - 1, j)});
    for (int i = 1; i + 1 < stacks; ++i) {
      s.triangles.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      s.triangles.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  }
  return s;
}

/// An open tube of `radius` (m) about the line through `centre` along x, from x = centre.x -
/// length / 2 to centre.x + length / 2, `around` × `along` quads split in two; both ends open
/// (two boundary loops); normals away from the axis.
inline SurfaceMesh tubeSurface(double radius, double length, int around, int along,
                               Vec3 centre = Vec3::Zero()) {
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
