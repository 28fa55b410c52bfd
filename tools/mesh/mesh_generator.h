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
inline const Vec3 kOrganSemiAxes{0.10, 0.075, 0.05};
/// Slab geometry, m.
inline constexpr double kSlabOuterRadius = 0.16;
inline constexpr double kSlabThickness = 0.025;
inline constexpr double kSlabLength = 0.30;
inline constexpr double kSlabOuterArc = 0.20;

/// The slab's dimensions (kSlab), m; the defaults are the shipped wall's. outer_radius >
/// thickness > 0, outer_arc < 2π outer_radius.
struct SlabShape {
  double outer_radius = kSlabOuterRadius;
  double thickness = kSlabThickness;
  double length = kSlabLength;       // along x, centred on x = 0
  double outer_arc = kSlabOuterArc;  // of the outer surface, centred on +z
};

/// The organ's ellipsoid and warp (kOrgan); the defaults are the shipped liver's. With u = x / a
/// (a = semi_axes[0]), the warp maps (x, y, z) to (x, y (1 - narrowing u), z (1 - taper u) +
/// lift (1 - u²)): |taper|, |narrowing| < 0.5 keep its Jacobian positive.
struct OrganShape {
  Vec3 semi_axes = kOrganSemiAxes;  // m, each > 0
  double taper = 0.3;      // thickness: 1 + taper at the right lobe's end (-x), 1 - taper at +x
  double narrowing = 0.1;  // width: 1 + narrowing at -x, 1 - narrowing at +x
  double lift = 0.01;      // m, the middle's rise (domed top, concave underside)
};

struct MeshRequest {
  Shape shape = Shape::kBox;
  Vec3 box_size{0.1, 0.01, 0.01};      // m, kBox only, each > 0
  SlabShape slab;                      // kSlab only
  OrganShape organ;                    // kOrgan only
  std::size_t target_elements = 1000;  // tetrahedra wanted, > 0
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
Vec3 warpOrgan(const Vec3& p, const OrganShape& shape = {});
/// The inverse of warpOrgan(): the point of the unwarped ellipsoid that goes to `q`.
Vec3 unwarpOrgan(const Vec3& q, const OrganShape& shape = {});

}  // namespace haystack::tools::mesh
