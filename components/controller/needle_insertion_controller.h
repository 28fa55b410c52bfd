#pragma once

#include <optional>
#include <string>
#include <vector>

#include "components/controller/obstacle_geometry.h"
#include "framework/base_mechanical_state.h"
#include "framework/base_topology.h"
#include "framework/component.h"
#include "framework/data.h"
#include "framework/link.h"

namespace haystack::components {

/// Why the insertion ended, or that it goes on.
enum class InsertionStatus {
  kInserting,
  kMaximalDepth,  // the base travelled maxDepth
  kLeftTarget,    // the tip entered the target and came out of it
  kHitObstacle,   // the shaft met an obstacle (a rib): the trajectory is infeasible
};

/// The status in words: "inserting", "maximal depth", "left target", "hit obstacle".
const char* insertionStatusName(InsertionStatus status);

/// Where the needle met an obstacle (world frame, m).
struct ObstacleHit {
  Index obstacle = 0;         // its position in the `obstacles` list
  std::string path;           // its mechanical state, e.g. "/Ribs/surface"
  Index triangle = 0;         // the triangle met, in the obstacle's topology
  Index segment = 0;          // the shaft segment met: from frame `segment` to frame `segment + 1`
  Vec3 point = Vec3::Zero();  // on the obstacle's surface: where the axis crosses it, or
                              // with a margin, its point nearest to the axis
  Vec3 shaft_point = Vec3::Zero();  // on the needle's axis (the same point when it crosses)
  double from_tip = 0;              // m, along the shaft from the tip back to shaft_point
  double depth = 0;                 // m, how far the base had been pushed
};

/// Drives a needle's base along a straight line at a constant speed (the paper: 4 cm/s), as a
/// surgeon's hand or a robot would: before every step the base frame (`index`, to be held by a
/// FixedConstraint so the solvers leave it where it is put) is moved to start + depth·direction,
/// depth = speed·t. It stops at `maxDepth`, or, with a `target` (a closed triangulated surface
/// whose points follow the tissue, e.g. a tumour mapped on the liver), when the needle tip (the
/// last frame), having entered the target, leaves it.
///
/// Obstacles (docs/architecture.md §3: ribs, bones; geometry only, no mechanics):
/// `obstacles="@../Ribs/surface @../Spine/surface"` lists Vec3d mechanical objects whose node
/// holds their triangles (a MeshTopology or TriangleSetTopologyContainer, found as the target's
/// is). After every step, each segment of the needle's axis (the polyline through its frames'
/// origins, base to tip) is tested against the obstacles' triangles; when one crosses or
/// touches a triangle (or comes within `obstacleMargin` of it, e.g. the needle's radius), the
/// insertion ends as kHitObstacle, the base is no longer pushed, and obstacleHit() says which
/// obstacle, where and at what depth. Obstacles are static unless mapped (their points are
/// read every step; a uniform grid over their triangles is rebuilt only when the points move),
/// so a few thousand triangles cost microseconds a step. The obstacle test comes before the
/// target's and the depth's: a path that touches a rib is infeasible whatever else happened.
class NeedleInsertionController : public Component {
 public:
  NeedleInsertionController();
  void init() override;
  void bwdInit() override;
  /// State: depth, status, whether the tip entered the target, the obstacle hit. The obstacles'
  /// grids are a cache (rebuilt when the points they were built from differ).
  void saveState(StateArchive& out) const override;
  void restoreState(const StateArchive& in) override;
  void onBeginStep(double time, double dt) override;
  void onEndStep(double time, double dt) override;

  InsertionStatus status() const { return status_; }
  /// m: how far the base has been pushed.
  double depth() const { return depth_; }
  /// Whether the tip has been inside the target.
  bool enteredTarget() const { return entered_; }
  /// Where the shaft met an obstacle, once the status is kHitObstacle; else empty.
  const std::optional<ObstacleHit>& obstacleHit() const { return hit_; }
  /// m: the depth at which it stops.
  double maxDepth() const { return *max_depth_; }
  /// The needle's frames (Rigid3d, base first).
  const MechanicalState<Rigid3Types>* needle() const { return needle_.get(); }
  /// The target's points (null without a target).
  const MechanicalState<Vec3Types>* target() const { return target_.get(); }
  /// The obstacles' states, in the order of the `obstacles` attribute.
  const MultiLink<MechanicalState<Vec3Types>>& obstacles() const { return obstacles_; }

 private:
  /// One obstacle, as bwdInit() found it, with its search grid.
  struct Obstacle {
    MechanicalState<Vec3Types>* state = nullptr;
    const BaseTopology* topology = nullptr;
    std::vector<Vec3> grid_points;  // the positions the grid was built from
    TriangleGrid grid;
  };

  bool tipInsideTarget() const;
  /// The shaft's contact with the obstacles nearest its tip, if any.
  std::optional<ObstacleHit> findObstacleHit();

  Link<MechanicalState<Rigid3Types>> needle_;
  Data<Index> index_;
  Data<double> speed_;
  Data<Vec3> direction_;
  Data<double> max_depth_;
  Link<MechanicalState<Vec3Types>> target_;
  Link<BaseTopology> target_topology_;
  MultiLink<MechanicalState<Vec3Types>> obstacles_;
  Data<double> obstacle_margin_;
  std::vector<Obstacle> obstacle_grids_;  // derived from the obstacles in bwdInit()
  std::vector<Index> candidates_;         // scratch: triangles near one segment
  std::vector<double> from_tip_;          // scratch: m, arc length from the tip to each frame
  Vec3 start_ = Vec3::Zero();
  Vec3 axis_ = Vec3::UnitX();
  double depth_ = 0;  // m
  bool entered_ = false;
  InsertionStatus status_ = InsertionStatus::kInserting;
  std::optional<ObstacleHit> hit_;
};

}  // namespace haystack::components
