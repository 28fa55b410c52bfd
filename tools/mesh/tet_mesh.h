#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "framework/types.h"

namespace haystack::tools::mesh {

/// Points in lexicographic order (x, then y, then z): for sorting and ordered maps.
struct LexicographicLess {
  bool operator()(const Vec3& a, const Vec3& b) const {
    return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end());
  }
};

using Tet = std::array<std::size_t, 4>;
using Tri = std::array<std::size_t, 3>;

/// A linear tetrahedral mesh, the generator's output. Indices are 0-based into `points`.
struct TetMesh {
  std::vector<Vec3> points;  // (n x 3), metres
  std::vector<Tet> tets;     // (n_tet x 4), positively oriented (signed volume > 0)
};

/// Shape measures of a mesh's tetrahedra.
struct MeshQuality {
  /// Radius ratio 3 r_in / r_circ: 1 for the regular tetrahedron, 0 for a flat one.
  double min_radius_ratio = 0;
  double mean_radius_ratio = 0;
  /// Smallest and largest dihedral angle over all tetrahedra, in degrees.
  double min_dihedral_deg = 0;
  double max_dihedral_deg = 0;
  /// Tetrahedra with signed volume <= 0 (inverted or flat).
  std::size_t inverted = 0;
  double volume = 0;                            // m³, sum of the signed volumes
  Vec3 min = Vec3::Zero(), max = Vec3::Zero();  // bounding box, m
};

/// Signed volume ((b - a) × (c - a)) · (d - a) / 6, m³.
double signedVolume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
/// Radius ratio 3 r_in / r_circ of one tetrahedron (0 when flat).
double radiusRatio(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
/// The smallest and largest of the six dihedral angles of one tetrahedron, in degrees.
std::array<double, 2> dihedralRange(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

MeshQuality computeQuality(const TetMesh& mesh);

/// The faces of exactly one tetrahedron, normals (right-hand rule) pointing out of the volume.
std::vector<Tri> boundaryTriangles(const TetMesh& mesh);
/// Below this radius ratio, a tetrahedron with two faces on the boundary is a sliver to peel.
inline constexpr double kSliverRadiusRatio = 0.15;
/// Largest angle between a sliver's two boundary faces' normals, degrees (a smooth surface).
inline constexpr double kSliverFaceAngle = 30.0;

/// Removes the flat tetrahedra (radius ratio < kSliverRadiusRatio) that lie on the boundary by
/// two faces within kSliverFaceAngle of each other: four surface nodes where the surface is
/// smooth, which an optimiser that keeps the boundary nodes fixed cannot improve. Taking one away
/// swaps the surface's diagonal there (its other two faces become the boundary) and loses the
/// sliver's volume. Kept when its other two faces' common edge is on the boundary already (the
/// surface would stop being manifold there). Returns how many were removed.
std::size_t peelBoundarySlivers(TetMesh& mesh);
/// Number of edges of `triangles` that are not shared by exactly two of them (0: closed surface).
std::size_t openEdgeCount(const std::vector<Tri>& triangles);

/// Writes the tetrahedra as Gmsh MSH 2.2 ASCII (physical and elementary tag 1), 17 digits.
/// False (with `error` set) when the file cannot be written.
bool writeVolumeMsh(const std::string& path, const TetMesh& mesh, std::string& error);
/// Writes `triangles` of `mesh` as a MSH 2.2 ASCII surface holding only their vertices
/// (renumbered in increasing order of the volume's numbering), physical and elementary tag 2.
bool writeSurfaceMsh(const std::string& path, const TetMesh& mesh,
                     const std::vector<Tri>& triangles, std::string& error);

}  // namespace haystack::tools::mesh
