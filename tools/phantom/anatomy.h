#pragma once

// Patient-like anatomies for the paper's 12 datasets (§5.2, Table 1), made analytically from a
// seed: the abdominal wall, the liver's shape and pose, the ribs, the vessel trees and three
// tumours per patient. Nothing here meshes (see phantom_writer.h): the anatomy is cheap to make
// and to check.
//
// World frame (that of scenes/insertion/needle_wall_liver.scn): x left-right along the wall's
// cylinder axis (the liver's right lobe at -x), y cranio-caudal (+y towards the head, where the
// ribs are), z out of the body; the skin's apex at the origin, the wall below it, the liver below
// the wall. Metres throughout.

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/mesh/mesh_generator.h"
#include "tools/mesh/rib_mesh.h"
#include "tools/mesh/tet_mesh.h"

namespace haystack::tools::phantom {

/// Table 1 of the paper: dataset k (1..12) is tumour (k - 1) % 3 + 1 of patient (k - 1) / 3 + 1.
struct TumourSpec {
  double diameter = 0;  // m, the tumour's largest extent
  double volume = 0;    // m³
  bool close_to_vessels = false;
  bool close_to_skin = false;
};
/// Dataset `k` in 1..12.
const TumourSpec& tableOne(int k);

/// Situation thresholds (the paper gives none; these are ours, checked by the tests).
/// Close to a vessel: the tumour's surface within this distance of a vessel's surface.
inline constexpr double kCloseToVessel = 0.005;
/// Not close to a vessel: every vessel farther than this from the tumour's surface.
inline constexpr double kFarFromVessel = 0.010;
/// Close to the skin: the tumour's surface within this distance of the skin (the liver's top
/// lies 2.6 to 3.6 cm under it).
inline constexpr double kCloseToSkin = 0.045;
/// Not close to the skin: the whole tumour deeper than this.
inline constexpr double kFarFromSkin = 0.055;

/// One branch of a vessel tree: a polyline with a radius at each node (a tapering tube).
struct VesselBranch {
  std::vector<Vec3> centreline;  // (n x 3), m, world frame, n >= 2
  std::vector<double> radius;    // (n), m, > 0
};

/// A vessel tree: the portal vein, the hepatic veins or the vena cava.
struct VesselTree {
  std::string name;  // "portal_vein", "hepatic_veins", "vena_cava"
  std::vector<VesselBranch> branches;
};

/// A ball of the liver where it is anchored (where a large vessel enters or leaves it, a
/// ligament). The paper anchors the liver in such small regions only (§5.1), so that it can also
/// move and turn as a whole under the needle. A vessel's entry is held rigidly; a ligament, a
/// fold of peritoneum, by springs to the rest positions (stiffness > 0): a rigid ball there
/// gathered the strain of a pushed lobe in the elements at its edge (docs/deformation.md §2).
struct FixedRegion {
  std::string name;
  Vec3 centre = Vec3::Zero();  // m, world frame
  double radius = 0;           // m
  double stiffness = 0;        // N/m per node; 0: held rigidly
};

/// The liver: the organ shape of `haystack mesh organ` with per-patient parameters, turned by
/// `yaw` about z and moved by `offset` (world = Rz(yaw) · warpOrgan(p) + offset).
struct LiverPose {
  mesh::OrganShape shape;
  double yaw = 0;                         // rad
  Vec3 offset = Vec3::Zero();             // m
  Vec3 toWorld(const Vec3& local) const;  // from the warped organ's frame
  Vec3 toLocal(const Vec3& world) const;  // its inverse
  /// (x/a)² + (y/b)² + (z/c)² of the unwarped point: < 1 inside the liver.
  double implicit(const Vec3& world) const;
};

/// An ellipsoidal tumour.
struct Tumour {
  int dataset = 0;  // k of DSk
  TumourSpec spec;
  Vec3 centre = Vec3::Zero();     // m, world
  std::array<Vec3, 3> axes{};     // orthonormal, world; axes[0] along the longest radius
  Vec3 radii = Vec3::Zero();      // m, radii[0] >= radii[1] >= radii[2]
  double vessel_distance = 0;     // m, surface to the nearest vessel's surface
  std::string nearest_vessel;     // its tree's name
  double skin_distance = 0;       // m, surface to the skin (nearest point)
  Vec3 entry = Vec3::Zero();      // m, the default entry point on the skin, above the tumour
  Vec3 direction = Vec3::Zero();  // unit, from the entry towards the centre
  double depth = 0;               // m, from the entry to the centre
  double rib_clearance = 0;       // m, from the straight path to the nearest rib's surface
};

/// One patient.
struct Anatomy {
  int patient = 0;  // 1..4
  std::uint32_t seed = 0;
  mesh::SlabShape wall;
  mesh::RibRequest ribs;
  LiverPose liver;
  std::vector<VesselTree> vessels;
  std::vector<FixedRegion> fixed;
  std::array<Tumour, 3> tumours;
};

struct AnatomyError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Patient `patient` (1..4) of seed `seed`: the same arguments give the same anatomy on every
/// machine (std::mt19937 with hand-written distributions). Throws AnatomyError when a tumour
/// cannot be placed as Table 1 asks (not seen with the default seed).
Anatomy makeAnatomy(std::uint32_t seed, int patient);

/// The tumour's surface: an ellipsoid triangulated from a subdivided icosahedron (`levels` 3:
/// 642 points, 1,280 triangles), scaled so that its enclosed volume is exactly the tumour's;
/// closed, normals outwards.
mesh::SurfaceMesh tumourSurface(const Tumour& tumour, int levels = 3);

/// The vessel tree's surface: one closed tube per branch (`around` points per section, flat end
/// caps); branches overlap where they join.
mesh::SurfaceMesh vesselSurface(const VesselTree& tree, int around = 12);

/// Distance from `p` to the surface of the vessel trees (negative inside a vessel), m, and the
/// tree it belongs to.
double vesselDistance(const std::vector<VesselTree>& trees, const Vec3& p, std::string* tree);
/// Distance from `p` (inside the wall or below it) to the skin, the wall's outer cylinder, m.
double skinDistance(const mesh::SlabShape& wall, const Vec3& p);

}  // namespace haystack::tools::phantom
