#pragma once

#include <cstddef>
#include <stdexcept>
#include <vector>

#include "tools/mesh/mesh_generator.h"
#include "tools/mesh/surface_mesh.h"
#include "tools/mesh/tet_mesh.h"

namespace haystack::tools::mesh {

/// Ribs for the planning scene (docs/architecture.md §3: obstacles, geometry only): `count` tubes
/// of circular section laid inside the abdominal-wall slab (kSlab), along x, on its +y side. In the
/// slab's cylindrical frame (axis along x through (y, z) = (0, -kSlabOuterRadius), angle θ from +z
/// towards +y) rib k's centreline is at the middle of the wall's thickness, radius
/// kSlabOuterRadius - kSlabThickness / 2 = 14.75 cm, at the angle
///     θ_k(x) = (first_y_angle + k · spacing / R) - droop · (x / half_length)²,
/// so the ribs are `spacing` apart along the arc and curve down (towards -y) at their ends, as
/// the costal arch does. Each tube is closed by a flat cap (a fan around its end's centre).
struct RibRequest {
  int count = 3;              // ribs, >= 1
  double radius = 0.005;      // m, of the tube's section (a rib about 1 cm thick), > 0
  double spacing = 0.0225;    // m, between neighbouring centrelines along the arc, > 2 radius
  double first_y = 0.039;     // m, y of the first rib's centreline at x = 0 (the one nearest
                              // the entry point), > radius
  double half_length = 0.14;  // m, the ribs run from x = -half_length to +half_length
  double droop = 0.015;       // m, how far (along the arc) a rib's ends are below its middle
  int around = 16;            // vertices around a section, >= 3
  double step = 0.01;         // m, between sections along a rib, > 0
  SlabShape slab;             // the wall they lie in (kSlabOuterRadius etc. above stand for
                              // its outer_radius, thickness, length and outer_arc)
};

struct RibError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// The ribs of `request`; throws RibError when a parameter is out of range or the ribs would
/// leave the slab (through its inner or outer surface, or its +y side).
SurfaceMesh generateRibs(const RibRequest& request);

/// The centreline of rib `k` (0 ≤ k < count) of `request` at `x` (|x| ≤ half_length), m.
Vec3 ribCentre(const RibRequest& request, int k, double x);

}  // namespace haystack::tools::mesh
