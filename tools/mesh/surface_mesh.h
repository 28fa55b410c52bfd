#pragma once

#include <vector>

#include "tools/mesh/tet_mesh.h"

namespace haystack::tools::mesh {

/// A triangulated surface (one or several pieces). Unless said otherwise closed, with normals
/// (right-hand rule) pointing outwards.
struct SurfaceMesh {
  std::vector<Vec3> points;  // (n x 3), metres
  std::vector<Tri> triangles;
};

/// The unit sphere as an icosahedron subdivided `levels` times (levels >= 0; 3: 642 points,
/// 1,280 triangles), points on the sphere, normals outwards.
SurfaceMesh icosphere(int levels);

/// The volume a closed surface encloses (divergence theorem), m³: positive for outward normals.
double enclosedVolume(const SurfaceMesh& surface);

/// The generalised winding number of `surface` (closed) about `p`: the sum of the solid angles
/// of its triangles seen from p over 4π (Van Oosterom & Strackee's formula). About 1 inside,
/// 0 outside for outward normals, whatever the mesh's small defects; O(triangles) per point.
double windingNumber(const SurfaceMesh& surface, const Vec3& p);

}  // namespace haystack::tools::mesh
