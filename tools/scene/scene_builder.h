#pragma once

// `haystack scene build`: a needle-insertion scene (the form of scenes/datasets/DSk/DSk.scn)
// from a user's segmented surface meshes: the skin, the liver, the vessels, bones and other
// organs, and the tumour (a mesh or an ellipsoid). The surfaces are checked and repaired
// (tools/mesh/surface_repair.h), the liver and the abdominal wall (a layer under the skin, over
// the liver) are meshed into tetrahedra with Gmsh, and the liver is fixed where the vessels
// reach its surface (enter it or run along it).

#include <array>
#include <cstddef>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "framework/types.h"

namespace haystack::tools::scene {

struct SceneBuildOptions {
  std::string skin, liver;           // surface files (.obj .stl .ply .vtk .vtu .msh)
  std::vector<std::string> vessels;  // surfaces that follow the liver (portal vein, vena cava, ...)
  std::vector<std::string> bones;    // obstacles (ribs, spine)
  std::vector<std::string> organs;   // other organs, obstacles too
  std::string tumour;                // a closed surface, or empty with tumour_centre given
  std::optional<Vec3> tumour_centre;   // in the files' unit
  Vec3 tumour_radii = Vec3::Zero();    // in the files' unit, axis-aligned, > 0
  double metres_per_unit = 1e-3;       // of every file and every length below given by the user
  std::string out;                     // output folder (created if missing)
  std::size_t wall_elements = 25000;   // tetrahedra wanted in the abdominal wall
  std::size_t liver_elements = 15000;  // and in the liver
  double wall_thickness = 0.025;       // m, the abdominal wall's (skin to the wall's inner face)
  double wall_radius = 0.15;     // m, the skin kept for the wall: within this of the entry point
  double fixed_radius = 0.02;    // m, liver nodes within this of a vessel's entry are fixed
  double entry_distance = 0.01;  // m, a vessel's points within this of the liver's surface
                                 // mark where it enters the liver or runs along it
};

/// Bad input (a file's defect, a tumour outside the liver, no vessel reaching the liver, an
/// approach the needle guide's joints cannot reach, ...):
/// the message names the file or option and the problem.
struct SceneBuildError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Builds and writes, under options.out:
///   scene.scn               the insertion scene (needle on the skin over the tumour), with its
///                           PlanningProblem (skin, tumour, bones, vessels, organs, guide, ...)
///   needle_guide.urdf       the needle guide the scene names (scenes/needle/needle_guide.urdf)
///   abdominal_wall.msh      the wall's tetrahedra; skin.msh the skin it was cut from (the
///                           scene's Skin)
///   liver.msh, liver_surface.msh, tumour.msh
///   vessel_NAME.msh, bone_NAME.msh, organ_NAME.msh   the cleaned surfaces (NAME: file stem)
///   build.json              inputs, repairs, mesh sizes and quality, fixed regions, entry
/// (all in metres) and prints what it read, repaired and meshed to `log`.
void buildScene(const SceneBuildOptions& options, std::ostream& log);

}  // namespace haystack::tools::scene
