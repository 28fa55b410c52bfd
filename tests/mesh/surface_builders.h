#pragma once

// Surfaces built in code for the surface reading and repair tests, and checks written without the
// repair code's helpers.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <map>
#include <numbers>
#include <utility>
#include <vector>

#include "tools/mesh/surface_mesh.h"

namespace haystack::testing {

using tools::mesh::enclosedVolume;
using tools::mesh::SurfaceMesh;
using tools::mesh::Tri;

/// The icosphere of tools/mesh with `levels` subdivisions (20 · 4^levels triangles), scaled to
/// `radius` (m) around `centre`.
inline SurfaceMesh icosphere(int levels, double radius, const Vec3& centre = {0, 0, 0}) {
  SurfaceMesh s = tools::mesh::icosphere(levels);
  for (Vec3& p : s.points)
    for (int k = 0; k < 3; ++k) p[k] = centre[k] + radius * p[k];
  return s;
}

/// A skin-like open band: the side of a cylinder of `radius` around z from z = 0 to `height`
/// (m), `around` x `rows` quads split in two, normals outward, open at its two ends.
inline SurfaceMesh openBand(std::size_t around, std::size_t rows, double radius, double height) {
  SurfaceMesh s;
  for (std::size_t j = 0; j <= rows; ++j)
    for (std::size_t i = 0; i < around; ++i) {
      const double a = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(around);
      s.points.push_back({radius * std::cos(a), radius * std::sin(a),
                          height * static_cast<double>(j) / static_cast<double>(rows)});
    }
  auto at = [&](std::size_t i, std::size_t j) { return j * around + i % around; };
  for (std::size_t j = 0; j < rows; ++j)
    for (std::size_t i = 0; i < around; ++i) {
      s.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      s.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return s;
}

/// The surface of the cube [0, side]³ (m), each face an n x n grid of squares split in two,
/// normals outward.
inline SurfaceMesh tessellatedBox(std::size_t n, double side) {
  SurfaceMesh s;
  std::map<Vec3, std::size_t, tools::mesh::LexicographicLess>
      index;  // the faces share their edges' points
  auto point = [&](int axis, double level, std::size_t i, std::size_t j) {
    Vec3 p;
    p[axis] = level;
    p[(axis + 1) % 3] = side * static_cast<double>(i) / static_cast<double>(n);
    p[(axis + 2) % 3] = side * static_cast<double>(j) / static_cast<double>(n);
    auto [it, inserted] = index.emplace(p, s.points.size());
    if (inserted) s.points.push_back(p);
    return it->second;
  };
  for (int axis = 0; axis < 3; ++axis)
    for (double level : {0.0, side})
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < n; ++j) {
          const std::size_t a = point(axis, level, i, j), b = point(axis, level, i + 1, j),
                            c = point(axis, level, i + 1, j + 1), d = point(axis, level, i, j + 1);
          // (u, v, axis) is right-handed: counter-clockwise in (u, v) faces +axis.
          if (level > 0) {
            s.triangles.push_back({a, b, c});
            s.triangles.push_back({a, c, d});
          } else {
            s.triangles.push_back({a, c, b});
            s.triangles.push_back({a, d, c});
          }
        }
  return s;
}

/// `b`'s triangles after `a`'s, as one surface.
inline SurfaceMesh merged(const SurfaceMesh& a, const SurfaceMesh& b) {
  SurfaceMesh s = a;
  for (const Vec3& p : b.points) s.points.push_back(p);
  for (const Tri& t : b.triangles)
    s.triangles.push_back({t[0] + a.points.size(), t[1] + a.points.size(), t[2] + a.points.size()});
  return s;
}

/// Directed edge uses: {edges used once in each direction (consistent interior edges), edges
/// used once (boundary), all other edges (inconsistent or non-manifold)}.
struct EdgeCounts {
  std::size_t consistent = 0, boundary = 0, other = 0;
};
inline EdgeCounts edgeCounts(const SurfaceMesh& s) {
  std::map<std::pair<std::size_t, std::size_t>, std::array<int, 2>> uses;
  for (const Tri& t : s.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::size_t a = t[k], b = t[(k + 1) % 3];
      ++uses[std::minmax(a, b)][a < b];
    }
  EdgeCounts c;
  for (const auto& [edge, n] : uses) {
    if (n[0] == 1 && n[1] == 1) {
      ++c.consistent;
    } else if (n[0] + n[1] == 1) {
      ++c.boundary;
    } else {
      ++c.other;
    }
  }
  return c;
}

}  // namespace haystack::testing
