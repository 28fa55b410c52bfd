#pragma once

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>

#include "tools/mesh/tet_mesh.h"

namespace haystack::tools::mesh {

/// The shapes `haystack mesh` makes. All in metres, no randomness: the same request gives the
/// same mesh on one machine (Gmsh runs on one thread).
enum class Shape {
  /// A box [0, LX] x [0, LY] x [0, LZ] (cantilever beams, convergence studies).
  kBox,
  /// A liver-like organ: an ellipsoid of semi-axes 10 x 7.5 x 5 cm centred at the origin, meshed,
  /// then warped by a smooth map (warpOrgan(): thick right lobe at -x, thin left lobe at +x,
  /// domed top) and optimised again by Gmsh: about 20 x 15 x 10.5 cm.
  kOrgan,
  /// An abdominal-wall-like slab: a section of a thick cylindrical shell, axis along x, outer
  /// radius 16 cm, 2.5 cm thick, 30 cm long (x), 20 cm of outer arc centred on +z; the outer
  /// surface's apex (the skin at the entry point) is at the origin.
  kSlab,
};

/// Organ geometry: the ellipsoid's semi-axes before the warp, m.
inline constexpr std::array<double, 3> kOrganSemiAxes = {0.10, 0.075, 0.05};
/// Slab geometry, m.
inline constexpr double kSlabOuterRadius = 0.16;
inline constexpr double kSlabThickness = 0.025;
inline constexpr double kSlabLength = 0.30;
inline constexpr double kSlabOuterArc = 0.20;

struct MeshRequest {
  Shape shape = Shape::kBox;
  std::array<double, 3> box_size = {0.1, 0.01, 0.01};  // m, kBox only, each > 0
  std::size_t target_elements = 1000;                  // tetrahedra wanted, > 0
};

struct GeneratedMesh {
  TetMesh mesh;
  double mesh_size = 0;  // m, Gmsh's target edge length of the final pass
  int passes = 0;        // meshing passes used to approach the target count
};

/// A failure of the mesher (Gmsh's own error text, or no tetrahedra).
struct MeshGenerationError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Meshes `request` with Gmsh, re-meshing with a corrected size until the tetrahedron count is
/// within 3% of the target (at most 5 passes). Initialises and finalises Gmsh itself, so call it
/// once per process at a time. Throws MeshGenerationError.
GeneratedMesh generateMesh(const MeshRequest& request);

/// The organ's warp, applied to the meshed ellipsoid (m → m). Smooth, with a positive Jacobian
/// determinant everywhere in the ellipsoid.
Point warpOrgan(const Point& p);

}  // namespace haystack::tools::mesh
