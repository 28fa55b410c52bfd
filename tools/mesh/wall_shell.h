#pragma once

#include <cstddef>
#include <stdexcept>

#include "tools/mesh/surface_mesh.h"
#include "tools/mesh/tet_mesh.h"

namespace haystack::tools::mesh {

/// A skin that cannot give a wall: nothing near the patch's centre, a bad thickness, an offset
/// that folds, an edge shared by more than two triangles. The message says where (m).
struct WallShellError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// The connected piece of an open `skin` (metres) kept for the abdominal wall: the skin cut by
/// the sphere of `radius` (m, > 0) about `centre` (m), through its triangles (a smooth rim: the
/// triangles crossing the sphere are split at their edges' crossings, a vertex within a fifth of
/// its shortest edge of the sphere taken as on it), the edge-connected component holding the skin
/// vertex nearest `centre`. Points: the used skin vertices in their input order, then the
/// crossings; orientation unchanged. Throws WallShellError when nothing is kept.
SurfaceMesh skinPatch(const SurfaceMesh& skin, const Vec3& centre, double radius);

/// Where wallShell() made the wall thinner than asked.
struct WallShellReport {
  std::size_t thinned_vertices = 0;  // skin vertices whose wall is thinner than the thickness
  double min_thickness = 0;          // m, the thinnest (the thickness when none was thinned)
  Vec3 thinnest_at = Vec3::Zero();   // m, the skin vertex where it is thinnest
};

/// The closed surface of a wall `thickness` (m, > 0) thick under an open, consistently oriented
/// `skin` (metres; either orientation; one or more boundary loops: a patch has one, a CT skin
/// cut at top and bottom has two). Made of the skin; its copy moved by `thickness` along the
/// smoothed vertex normals (averaged over about `thickness` around each vertex) towards the side
/// where `inside` lies (m; a point in the body, e.g. the liver's centre; decided at the skin
/// vertex nearest it); and a band of triangles joining each boundary loop to its copy, in layers
/// about as tall as the boundary's edges are long. Normals point out of the wall; points: the
/// skin's used vertices (in their order), then their copies, then the band's inner layers.
/// Where the copy would fold (a copied triangle turns by more than 60° against its original:
/// the skin's radius of curvature is smaller than the thickness there, as on a bump or a
/// crease), the wall thins: those triangles' vertices go less deep, 30 % at a time, the depth
/// tapering back to the thickness at 1 in 5 along the skin, until nothing folds; `report` (when
/// given) says where and how thin.
/// Throws WallShellError when it would have to be thinner than a fifth of the thickness (a spike
/// or a crease too sharp for any wall), naming where; also when an edge has more than two
/// triangles or they are oriented inconsistently, or the result encloses no volume. A copy
/// that crosses a distant part of the skin (a body thinner than twice the wall) is not detected.
SurfaceMesh wallShell(const SurfaceMesh& skin, double thickness, const Vec3& inside,
                      WallShellReport* report = nullptr);

}  // namespace haystack::tools::mesh
