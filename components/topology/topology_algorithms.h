#pragma once

#include <array>
#include <string>
#include <vector>

#include "components/topology/hexahedron.h"
#include "framework/types.h"

namespace haystack::components {

/// SOFA's numbering of the 6 edges of a tetrahedron (a, b, c, d) = (0, 1, 2, 3).
inline constexpr std::array<std::array<int, 2>, 6> kTetrahedronEdges = {
    {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}}};
/// SOFA's numbering of the 4 faces of a tetrahedron; face i is opposite vertex i, and its normal
/// (right-hand rule) points out of a positively oriented tetrahedron (see signedVolume()).
inline constexpr std::array<std::array<int, 3>, 4> kTetrahedronFaces = {
    {{1, 2, 3}, {0, 3, 2}, {1, 3, 0}, {0, 2, 1}}};

/// Signed volume of the tetrahedron (a, b, c, d), ((b - a) × (c - a)) · (d - a) / 6; positive when
/// d is on the side of the triangle (a, b, c) its normal points to. Units: those of the points³.
double signedVolume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// The faces of a tetrahedral mesh.
struct TetrahedronFaces {
  /// Every face once, in SOFA's order (tetrahedron by tetrahedron, faces as kTetrahedronFaces),
  /// oriented as in the first tetrahedron that has it, rotated to start at its smallest index.
  std::vector<Triangle> all;
  /// The faces of exactly one tetrahedron, in the order of `all`, normals pointing out of the
  /// volume. With positions, the orientation of each tetrahedron is taken from its signed volume;
  /// without, tetrahedra are taken as positively oriented.
  std::vector<Triangle> boundary;
  /// Non-empty when a face belongs to more than two tetrahedra (not a manifold), e.g.
  /// `the face (1 2 3) belongs to tetrahedra 0, 4 and 7; a face belongs to at most 2`.
  std::string problem;
};

/// The faces of `tetrahedra`; `positions` may be empty (then orientation is by index order).
TetrahedronFaces computeTetrahedronFaces(const std::vector<Tetrahedron>& tetrahedra,
                                         const std::vector<Vec3>& positions);
/// The unique edges of `tetrahedra` in SOFA's order (tetrahedron by tetrahedron, edges as
/// kTetrahedronEdges), each written (smaller index, larger index).
std::vector<Edge> computeTetrahedronEdges(const std::vector<Tetrahedron>& tetrahedra);
/// The unique edges of a surface in SOFA's order: first those of the triangles, edge j of triangle
/// t being (t[j+1], t[j+2]) as first met, then the new ones of the quads, edge j of quad q being
/// (q[j+1], q[j+2]) written (smaller, larger).
std::vector<Edge> computeSurfaceEdges(const std::vector<Triangle>& triangles,
                                      const std::vector<Quad>& quads);
/// The unique faces of `hexahedra`, hexahedron by hexahedron, each as first met and seen from
/// outside for VTK's numbering: 0 3 2 1, 4 5 6 7, 0 1 5 4, 1 2 6 5, 2 3 7 6, 3 0 4 7.
std::vector<Quad> hexahedronFaces(const std::vector<Hexahedron>& hexahedra);

}  // namespace haystack::components
