#pragma once

// The XML of a needle-insertion scene in the form of scenes/insertion/needle_wall_liver.scn, on
// any anatomy: the abdominal wall (linear FEM, fixed farther than 10 cm from the entry), the liver
// (corotational FEM, fixed in given regions) with the tumour and the vessels mapped to it, the
// skin and static obstacles (ribs, bones, other organs), the needle straight outside the skin,
// placed by the URDF needle guide (scenes/needle/needle_guide.urdf) along the insertion
// direction, and the PlanningProblem that tells the planner which is which. Written by
// `haystack phantom` (DSk.scn) and `haystack scene build`.

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "framework/types.h"

namespace haystack::tools::scene {

/// An axis-aligned box of liver nodes held fixed, m, world frame.
struct FixedBox {
  Vec3 min = Vec3::Zero(), max = Vec3::Zero();
};
/// A ball of liver nodes, m, world frame, held fixed or, with a stiffness, by springs to their
/// rest positions (a compliant anchor: a ligament).
struct FixedBall {
  Vec3 centre = Vec3::Zero();
  double radius = 0;     // m, > 0
  double stiffness = 0;  // N/m per node, >= 0; 0: held rigidly
};

/// A triangulated surface of the scene: a Node `name` holding the mesh `file`.
struct SceneSurface {
  std::string name;  // the Node's name: a valid XML name, unique in its parent
  std::string file;  // the mesh's path, relative to the scene file
};

/// Every path below is relative to the scene file (the scene names nothing outside its folders).
struct InsertionScene {
  std::string comment;  // the text of the XML comment at the top (no "--" in it)
  std::string wall_mesh, liver_mesh, tumour_mesh;  // tetrahedra, tetrahedra, a closed surface
  std::string skin_mesh;   // the skin's triangles (may be open): where the needle may enter
  std::string guide_file;  // the needle guide's URDF (a copy of needleGuideUrdf())
  /// Where the scene's x, y, z point in the patient (PlanningProblem's patientAxes, e.g.
  /// "L S A"); "" leaves the problem's default ("L P S").
  std::string patient_axes;
  /// The liver's fixed nodes: those in any of the boxes, or in any of the balls (one list only).
  std::vector<FixedBox> fixed_boxes;
  std::vector<FixedBall> fixed_balls;
  std::string fixed_comment;  // says what the fixed regions are
  /// Surfaces that follow the liver (BarycentricMapping): the vessels.
  std::vector<SceneSurface> mapped;
  /// Static surfaces the needle must not cross, all of them the NeedleInsertionController's
  /// obstacles; for the planner, bones (ribs, spine: PlanningProblem's bones) and other organs
  /// (its organs).
  std::vector<SceneSurface> bones;
  std::vector<SceneSurface> organs;
  Vec3 entry = Vec3::Zero();      // m, the needle's entry point on the skin
  Vec3 direction = Vec3::Zero();  // unit, the insertion direction
  double max_depth = 0;           // m, travel past the entry at which the controller stops, > 0
};

/// The scene's XML text. Throws std::invalid_argument when `scene` is inconsistent (no or both
/// fixed lists, a zero direction, max_depth <= 0, no skin or guide file, "--" in a comment).
std::string insertionSceneXml(const InsertionScene& scene);

/// The file name writers give the needle guide's URDF in the scene's folder (or the folder of a
/// set of scenes).
inline constexpr const char* kNeedleGuideFile = "needle_guide.urdf";

/// The text of scenes/needle/needle_guide.urdf as it was when the program was built (embedded by
/// CMake): what a writer saves next to its scenes.
std::string_view needleGuideUrdf();

/// One joint value of the needle guide, m or rad.
struct GuideSetting {
  const char* joint;
  double value;
};

/// The guide's joint values that put the needle on `entry` (m) along the unit `direction`:
/// entry_x, entry_y, entry_z = entry; azimuth a and tilt t of v = (sin t cos a, sin t sin a,
/// -cos t), with t in [0, pi] and a in (-pi, pi] (0 for a vertical direction).
std::array<GuideSetting, 5> guideSettings(const Vec3& entry, const Vec3& direction);

/// `v` with 9 significant digits, the form every number of the scene has.
std::string sceneNumber(double v);

}  // namespace haystack::tools::scene
