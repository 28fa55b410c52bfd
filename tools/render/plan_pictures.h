#pragma once

// The planner's pictures, from plain data (so that they do not follow the planner's types):
// - the cost map of the insertion zone (the paper's Fig. 2): phase 2's colour map of f on the
//   zone, its connected components, phase 3's optima;
// - the static plan's straight trajectory against the planned, curved one, over the static
//   anatomy (grey) and the deformed one at the end of the planned insertion (in colour), as in
//   the paper's Fig. 3 and Fig. 8.
// Lengths in m, world frame. Bad input throws std::invalid_argument naming the problem.

#include <string>
#include <utility>
#include <vector>

#include "framework/types.h"
#include "tools/render/png_image.h"
#include "tools/render/surface_renderer.h"

namespace haystack::tools::render {

/// A triangle surface with its name (the legend's text).
struct NamedSurface {
  std::string name;
  std::vector<Vec3> points;         // (n x 3), m, world frame
  std::vector<Triangle> triangles;  // (m x 3), indices into points
};

// The cost gradient's stops (phase 2's colour map: blue for the best f of the map, through green
// and orange, to red for the worst) and the colour of infeasible points.
inline constexpr Rgb kCostBest{30, 70, 235};
inline constexpr Rgb kCostGood{40, 190, 70};
inline constexpr Rgb kCostPoor{250, 150, 30};
inline constexpr Rgb kCostWorst{215, 30, 25};
inline constexpr Rgb kInfeasible{150, 150, 150};

/// The gradient's colour at t in [0, 1] (clamped): kCostBest at 0, kCostGood at 1/3, kCostPoor
/// at 2/3, kCostWorst at 1, linear (in sRGB values, rounded) between; NaN: kInfeasible.
Rgb costColour(double t);

/// The colour of connected component k (0-based) of a cost map: a palette (magenta, cyan,
/// white, pink, violet, yellow) far from the gradient's colours, repeated after 6.
Rgb componentColour(int k);

/// A locally optimal insertion of phase 3: a straight needle from its entry to its tip.
struct CostMapOptimum {
  Vec3 entry = Vec3::Zero();  // m, on the skin
  Vec3 tip = Vec3::Zero();    // m, in the target
  double f = 1;               // its cost, in [0, 1]
  bool best = false;          // the best of all (at most one)
  int component = -1;         // the connected component it was started from (0-based), -1: none
};

/// What the cost map shows.
struct CostMapPicture {
  std::string title;
  /// The insertion zone (phase 1) as a surface whose points carry f (phase 2).
  std::vector<Vec3> zone_points;         // (n x 3), m, on the skin
  std::vector<Triangle> zone_triangles;  // indices into zone_points
  std::vector<double> f;                 // one per zone point, in [0, 1]; NaN: infeasible
  /// One per zone point: the connected component it belongs to (0-based), -1: none; empty: no
  /// components.
  std::vector<int> component;
  /// In (0, 1]. 1: the map's colours as they are (the anatomy under the zone shows in the side
  /// panel only); below 1 the target and vessels under the zone tint it in the first panel.
  double zone_opacity = 1.0;
  NamedSurface skin;  // the whole skin, drawn translucent around the zone
  NamedSurface target;
  std::vector<NamedSurface> bones;
  std::vector<NamedSurface> vessels;
  std::vector<CostMapOptimum> optima;
};

/// The colour bar's range: the smallest and the largest finite f of the zone ({NaN, NaN} when
/// every point is infeasible).
std::pair<double, double> costRange(const CostMapPicture& picture);

/// The 3-D part of the cost map picture: the skin (translucent); the zone, each triangle cut in
/// 16 with f interpolated (a point is infeasible where the infeasible corners weigh at least
/// half), coloured by costColour((f - min) / (max - min)) and lifted 0.2 mm towards the first
/// panel's camera so that the skin around does not cover it; the target, bones and vessels; each
/// component's outline (on top: through the midpoints of the zone's edges between its points and
/// the others, and along the zone's border between two of its points) and the optima (on top,
/// in their component's colour; the best one black and wider).
RenderScene costMapScene(const CostMapPicture& picture);

/// The options of the 3-D part of a width x height picture (the colour bar takes a strip at the
/// right, so the panels are narrower): two panels, looking along the best optimum's direction
/// (into the body; else the first optimum's, else from the zone to the target, else -z) and from
/// the side (the needle pointing down), fitted to the zone, the target and the optima.
RenderOptions costMapOptions(const CostMapPicture& picture, int width, int height);

/// The picture: costMapScene() drawn with costMapOptions() at the left, the components' numbers
/// next to them, a ring around the best entry, and the colour bar with its f range at the right.
Image renderCostMap(const CostMapPicture& picture, int width, int height);
/// Writes renderCostMap() as a PNG (PngError when it cannot be written).
void writeCostMapPicture(const CostMapPicture& picture, const std::string& png, int width,
                         int height);

/// What an anatomical surface is, for its colour.
enum class AnatomyKind { kSkin, kTarget, kVessel, kBone, kOrgan };

/// A surface before (G_S) and after (G_D) the planned insertion.
struct AnatomySurface {
  AnatomyKind kind = AnatomyKind::kOrgan;
  NamedSurface static_surface;
  /// At the end of the planned insertion; no points: not deformed (a bone), the static one is
  /// drawn in colour.
  NamedSurface deformed_surface;
};

/// A needle path: a plan's straight line, a simulated needle's axis.
struct TrajectoryLine {
  std::string name;          // legend text, e.g. "static plan"
  std::string outcome;       // appended to the legend text, e.g. "missed target"; "" for none
  std::vector<Vec3> points;  // m, from the entry to the tip
  Rgb colour;
  double width = 3;  // pixels, > 0
  bool dashed = false;
};

/// What the trajectory picture shows.
struct TrajectoryPicture {
  std::string title;
  std::vector<AnatomySurface> surfaces;
  std::vector<TrajectoryLine> lines;
  /// The insertion direction the panels look across; zero: the first line's, from its first
  /// point to its last.
  Vec3 direction = Vec3::Zero();
  /// The zoom panels' box (m); empty: the target's (static and deformed) and the last 6 cm of
  /// each line, 5 mm more on each side.
  Eigen::AlignedBox3d zoom_box = Eigen::AlignedBox3d();
};

/// The trajectory picture's scene: the static target and vessels grey and translucent; the
/// deformed ones in colour (the target translucent green, vessels opaque, organs faint); the skin
/// faint; the bones; the lines drawn over the surfaces (a bone or a vessel in front does not hide
/// them; among themselves the nearer one shows), their outcomes in the legend, dashed ones in
/// 10 px dashes.
RenderScene trajectoryScene(const TrajectoryPicture& picture);
/// Three panels of a width x height picture: two zooms looking across the insertion direction
/// from two perpendicular sides (the needle pointing down) and an overview (the first side,
/// fitted to everything but the skin), with a scale bar.
RenderOptions trajectoryOptions(const TrajectoryPicture& picture, int width, int height);
Image renderTrajectory(const TrajectoryPicture& picture, int width, int height);
void writeTrajectoryPicture(const TrajectoryPicture& picture, const std::string& png, int width,
                            int height);

}  // namespace haystack::tools::render
