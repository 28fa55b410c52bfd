#pragma once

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
SurfaceMesh skinPatch(const SurfaceMesh& skin, const Point& centre, double radius);

/// The closed surface of a wall `thickness` (m, > 0) thick under an open, consistently oriented
/// `skin` (metres; either orientation; one or more boundary loops: a patch has one, a CT skin
/// cut at top and bottom has two). Made of the skin; its copy moved by `thickness` along the
/// smoothed vertex normals (averaged over about `thickness` around each vertex) towards the side
/// where `inside` lies (m; a point in the body, e.g. the liver's centre; decided at the skin
/// vertex nearest it); and a band of triangles joining each boundary loop to its copy, in layers
/// about as tall as the boundary's edges are long. Normals point out of the wall; points: the
/// skin's used vertices (in their order), then their copies, then the band's inner layers.
/// Throws WallShellError when the offset folds (a copied triangle turns over: the thickness
/// exceeds the skin's radius of curvature there), naming where; also when an edge has more than
/// two triangles or they are oriented inconsistently, or the result encloses no volume. A copy
/// that crosses a distant part of the skin (a body thinner than twice the wall) is not detected.
SurfaceMesh wallShell(const SurfaceMesh& skin, double thickness, const Point& inside);

}  // namespace haystack::tools::mesh
