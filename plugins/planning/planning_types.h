#pragma once

// The vocabulary of the planner (docs/planning.md; the paper's §4.1–4.2): insertion settings,
// the geometry a plan is made on (static G_S or deformed G_D), the cost terms of Eq. 1 and the
// outcome of a simulated insertion. Lengths in m, angles in rad, world frame (the scene's).

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "framework/types.h"

namespace haystack::planning {

/// A triangle surface: the skin, the target, an obstacle.
struct TriangleSurface {
  std::string name;                 // where it comes from, e.g. "/Liver/PortalVein/surface"
  std::vector<Vec3> points;         // (n x 3), m, world frame
  std::vector<Triangle> triangles;  // (m x 3), indices into points
};

/// What the planner plans on: the static anatomy (G_S) or the deformed one after a simulated
/// insertion (G_D).
struct PlanningGeometry {
  TriangleSurface skin;                  // where the needle may enter; may be open (a CT skin is)
  TriangleSurface target;                // closed: the tumour
  std::vector<TriangleSurface> bones;    // ribs, spine: never crossed (strict), f2 keeps away
  std::vector<TriangleSurface> vessels;  // never crossed (strict), f1 keeps away
  std::vector<TriangleSurface> organs;   // other organs: never crossed (strict)
};

/// The clinical parameters of a plan (the scene's PlanningProblem gives them).
struct PlanningParameters {
  double needle_radius = 0.000635;  // m, > 0: clearance from obstacles is measured from the shaft
  /// m, > 0: the longest straight path from the skin to the tip (the needle's length less what
  /// stays outside the body).
  double max_depth = 0.15;
  double ablation_margin = 0.005;  // m, >= 0: healthy tissue to ablate around the tumour
  /// >= 1: the ablation ellipsoid's semi-axis along the needle over its radial semi-axis.
  double ablation_aspect = 1.5;
  /// Eq. 1's weights w1 (vessels), w2 (bones), w3 (ablation volume), w4 (insertion depth); >= 0,
  /// not all 0.
  std::array<double, 4> weights = {1, 1, 1, 1};
  /// m, > 0: distance of the path from the vessels (f1) and the bones (f2) at which the cost
  /// falls to 0 (farther is no better).
  double vessel_distance = 0.02;
  double bone_distance = 0.02;
  /// rad, in (0, pi/2): the largest angle between the needle and the skin's inward normal.
  double max_incidence = 1.0471975511965976;  // 60 degrees
};

/// Insertion settings IS (paper §4.1): the entry point P on the skin, the direction v, the depth d.
/// The needle's tip ends at entry + depth · direction when nothing deforms.
struct InsertionSettings {
  Vec3 entry = Vec3::Zero();        // m, world frame, on the skin
  Vec3 direction = -Vec3::UnitZ();  // unit, world frame, into the body
  double depth = 0;                 // m, > 0, from the entry to the tip along the direction
};

/// The direction as the URDF needle guide's two angles (scenes/needle/needle_guide.urdf):
/// v = (sin t cos a, sin t sin a, -cos t), a the azimuth about +z from +x towards +y, t the tilt
/// from the patient's -z.
struct DirectionAngles {
  double azimuth = 0;  // rad, in (-pi, pi]
  double tilt = 0;     // rad, in [0, pi]
};
DirectionAngles directionAngles(const Vec3& unit_direction);
Vec3 directionFromAngles(const DirectionAngles& angles);

/// The soft-constraint costs of a trajectory (Eq. 1), each in [0, 1], lower is better: the three
/// of the paper's ablation planning (§4.1) and the insertion depth, which the paper lists among
/// the soft constraints ("minimizing the insertion depth") and which keeps the plan from the
/// longest oblique path an elongated tumour's f3 favours.
struct CostTerms {
  double vessels = 1;   // f1: closeness of the path to the vessels
  double bones = 1;     // f2: closeness of the path to the bones
  double ablation = 1;  // f3: the healthy share of the ablation volume
  double depth = 1;     // f4: the path's length in the body over the deepest path allowed
  double total = 1;     // f = Σ w_c f_c / Σ w_c; 1 for an infeasible trajectory
};

/// Eq. 1.
double weightedCost(const CostTerms& terms, const std::array<double, 4>& weights);
/// f4: the depth (m, >= 0) over the deepest path allowed (m, > 0), clamped to [0, 1].
double depthCost(double depth, double max_depth);

/// How a (simulated) insertion ended.
enum class Outcome {
  kReachedTarget,  // the tip ended inside the (deformed) target, no strict constraint violated
  kMissedTarget,   // the tip ended outside the target
  kHitObstacle,    // the path met a bone, a vessel or an organ (or the strict constraints fail)
  kFailed,         // the simulation could not be run or diverged (see the reason)
};
/// "reached target", "missed target", "hit obstacle", "failed".
const char* outcomeName(Outcome outcome);

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

}  // namespace haystack::planning
