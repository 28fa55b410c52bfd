#pragma once

#include <cstddef>
#include <numbers>
#include <string>

#include "tools/mesh/mesh_generator.h"
#include "tools/mesh/surface_mesh.h"
#include "tools/mesh/tet_mesh.h"

namespace haystack::tools::mesh {

/// Angle between neighbouring input triangles above which their common edge is a feature (a
/// rim, a crease) that the remeshed surface keeps as a curve, radians (40°).
inline constexpr double kFeatureAngle = 40.0 * std::numbers::pi / 180.0;

/// The worst radius ratio wanted of a mesh (the phantom's meshes have 0.19 and more): below it,
/// meshEnclosedVolume tries the final size once more with another surface mesher.
inline constexpr double kWantedRadiusRatio = 0.15;

/// Tetrahedralises the volume enclosed by `surface` (closed, manifold, outward normals, no
/// self-intersection; metres): Gmsh classifies the triangles into smooth patches (edges sharper
/// than kFeatureAngle are kept as curves) and reparametrises them, remeshes the surface at a
/// uniform size (Frontal-Delaunay) and fills the volume (Delaunay, then Gmsh's optimiser, then
/// peelBoundarySlivers()), re-meshing with a corrected size until the tetrahedron count is within
/// 3% of `target_elements` (≤ 5 passes, as generateMesh). If the worst radius ratio is then under
/// kWantedRadiusRatio, one more pass at the final size with MeshAdapt's surface meshes, kept if
/// better and still within 3% (counted in `passes`). The new surface nodes lie on the input
/// triangles, so the mesh's volume follows the input's within discretisation (convex parts lose
/// a little). Deterministic (one thread); initialises and finalises Gmsh itself, so one call per
/// process at a time. Throws MeshGenerationError: the surface is empty, not closed, encloses no
/// volume (inward normals), or Gmsh fails (its text).
GeneratedMesh meshEnclosedVolume(const SurfaceMesh& surface, std::size_t target_elements);

/// What is wrong with `surface`'s triangles' vertex indices ("a triangle refers to vertex 7 of a
/// surface of 5"), or "" when all are in range.
std::string triangleIndexError(const SurfaceMesh& surface);

}  // namespace haystack::tools::mesh
