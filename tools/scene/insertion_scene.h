#pragma once

// The XML of a needle-insertion scene in the form of scenes/insertion/needle_wall_liver.scn, on
// any anatomy: the abdominal wall (linear FEM, fixed farther than 10 cm from the entry), the liver
// (corotational FEM, fixed in given regions) with the tumour and the vessels mapped to it, static
// obstacles (ribs, bones, other organs), and the needle straight outside the skin, pointing along
// the insertion direction. Written by `haystack phantom` (DSk.scn) and `haystack scene build`.

#include <array>
#include <string>
#include <vector>

namespace haystack::tools::scene {

using Point = std::array<double, 3>;

/// An axis-aligned box of liver nodes held fixed, m, world frame.
struct FixedBox {
  Point min{}, max{};
};
/// A ball of liver nodes held fixed, m, world frame.
struct FixedBall {
  Point centre{};
  double radius = 0;  // m, > 0
};

/// A triangulated surface of the scene: a Node `name` holding the mesh `file`.
struct SceneSurface {
  std::string name;  // the Node's name: a valid XML name, unique in its parent
  std::string file;  // the mesh's path, relative to the scene file
};

struct InsertionScene {
  std::string comment;  // the text of the XML comment at the top (no "--" in it)
  std::string wall_mesh, liver_mesh, tumour_mesh;  // tetrahedra, tetrahedra, a closed surface
  /// The liver's fixed nodes: those in any of the boxes, or in any of the balls (one list only).
  std::vector<FixedBox> fixed_boxes;
  std::vector<FixedBall> fixed_balls;
  std::string fixed_comment;  // says what the fixed regions are
  /// Surfaces that follow the liver (BarycentricMapping): the vessels.
  std::vector<SceneSurface> mapped;
  /// Surfaces the needle must not cross (NeedleInsertionController obstacles): ribs, bones.
  std::vector<SceneSurface> obstacles;
  Point entry{};         // m, the needle's entry point on the skin
  Point direction{};     // unit, the insertion direction
  double max_depth = 0;  // m, travel past the entry at which the controller stops, > 0
};

/// The scene's XML text. Throws std::invalid_argument when `scene` is inconsistent (no or both
/// fixed lists, a zero direction, max_depth <= 0, "--" in a comment).
std::string insertionSceneXml(const InsertionScene& scene);

/// The needle's 21 frames as a Rigid3d position list: base first, the tip 5 mm outside `entry`,
/// 8.5 mm apart along `direction` (unit), every frame's x axis along `direction`.
std::string needleFrames(const Point& entry, const Point& direction);

/// `v` with 9 significant digits, the form every number of the scene has.
std::string sceneNumber(double v);

}  // namespace haystack::tools::scene
