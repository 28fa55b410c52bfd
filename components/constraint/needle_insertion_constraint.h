#pragma once

#include <array>
#include <optional>
#include <vector>

#include "components/constraint/needle_insertion_state.h"
#include "components/constraint/needle_shaft.h"
#include "components/constraint/tissue_point_locator.h"
#include "components/topology/topology_container.h"
#include "framework/base_constraint.h"
#include "framework/base_mechanical_state.h"
#include "framework/data.h"
#include "framework/link.h"

namespace haystack::components {

/// A flexible needle inserted into one tissue (paper §4.4; Duriez et al. 2009): puncture of the
/// tissue surface, cutting at the tip, friction along the shaft, all as Lagrangian constraint
/// rows solved by the constraint solver (FreeMotionAnimationLoop).
///
/// Needle: a Rigid3d state whose nodes 0..n−1 lie along the shaft in index order, node n−1 the
/// tip; the shaft is the polyline of the frame origins. Needle coordinate σ (m): rest arc length
/// from node 0. The axis near a point of element (i, i+1) is the chord x_{i+1} − x_i normalised;
/// the tip axis `a` is that of the last element.
/// Tissue: a Vec3d state with tetrahedra (its topology); the puncturable surface is the boundary
/// of the tetrahedra (TopologyContainer::boundaryTriangles, outward normals).
///
/// Rows (violation d in m, d = dir·(X − P), X the needle point, P the tissue point; λ in N,
/// λ > 0 pushes the needle along dir and the tissue against it):
/// - puncture (before the tip entered): the tip against a point P of the tissue's boundary: a
///   unilateral row along the tip axis, dir = −a (the tissue resists the advance), and two
///   lateral rows (dir ⊥ a), with the law UnilateralWithFrictionResolution(tipFriction,
///   punctureForce): a sharp tip engaged in the surface does not skid on it while the lateral
///   force stays within tipFriction times the axial one. P is, until the tip touches, the point
///   where the tip axis meets the boundary (the triangle nearest along the axis, facing the
///   needle; the tip and its axis as they were at the start of the step, not the free motion's
///   sprung-back ones); from the first step with a contact force, the same material point of
///   that triangle (barycentric), so the surface is dragged and indented as a real tip would. It is
///   released (and searched again along the axis) when the force falls to zero or the tip slides
///   (the lateral force on the friction cone). When the axial force reaches punctureForce the
///   surface is punctured. (A frictionless point contact, tipFriction = 0, slides into the
///   funnel it pokes in a soft surface and never needs the puncture force.)
/// - tip (inside): P the material point where the tip last cut, barycentric in its tetrahedron;
///   two lateral bilateral rows (dir ⊥ a) and an axial row dir = −a with
///   ThresholdResolution(cuttingForce, positive only): the tissue resists the advance up to the
///   cutting force and does not hold the needle back on retraction. After a step in which the tip
///   moved ahead of P, P is moved to the tip (the cut extends). While the newest shaft point is
///   less than pointSpacing/2 behind the tip, the tip keeps its axial row only: that point holds
///   it laterally, and two nearly identical lateral blocks stall Gauss-Seidel.
///   Note: in a P1 tetrahedron the lateral field along a straight line is affine, so more than two
///   points per tetrahedron (or several on one edge) give redundant lateral rows; choose
///   pointSpacing of the order of the mesh size.
/// - shaft: each tissue point created along the path (every pointSpacing of advance, at the tip)
///   is tied to the needle point of coordinate σ it faced at the end of the last step: two lateral
///   bilateral rows and an axial row ThresholdResolution(frictionForce, both directions),
///   dir = −axis. After each step σ is re-projected (closest point of the shaft), so the point
///   slides along the needle when it slips; points ahead of the tip are removed (retraction).
///
/// Jacobians: needle side (1 − s) on node i's translation and s on node i+1's for a point at
/// parameter s of element (i, i+1); tissue side −w_k on the nodes of the point's tetrahedron
/// (barycentric weights w_k, fixed at creation). The directions (normal, axis, lateral basis) are
/// those of the needle at the start of the step (onBeginStep), held through the step: d is then
/// linear in the positions and H its exact derivative. Not the free motion's, as SOFA takes
/// them: without the tissue's forces the needle springs back towards straight in the free
/// motion, by a share that depends on dt (a light, stiff needle: ω²dt²/(1 + ω²dt²) with ω the
/// bending mode's frequency, about 0.6 at dt = 0.01 s and 0.3 at 0.005 s for the 18 G needle of
/// the datasets), and the cut path followed that share (docs/deformation.md §6). The rotation
/// DoFs of the frames get no entries (the frame origins carry the shaft).
///
/// Spread (spreadRadius R > 0): every row's tissue side acts on the nodes within R of its point,
/// with weights that make the nodal forces statically equivalent to the point force
/// (tissue_patch.h), instead of the 4 nodes of one tetrahedron (or 3 of a triangle): the load of a
/// needle on a capsule, and along a shaft, is carried by a region of tissue, not a point; with R
/// fixed the response converges as the mesh is refined, where a point load's grows without bound.
/// The weights are computed when the point is created (at the positions of that moment) and then
/// kept, as the barycentric ones are.
///
/// - exit: when the tip, advancing, is in no tetrahedron any more, it has come out through the
///   far side (of an abdominal wall, say): it loses its rows and no shaft points are created
///   outside the tissue until it is back inside (one that falls inside, passed in the same step
///   as the far side, is still made); the shaft points keep holding the needle.
///
/// State (saveState): NeedleInsertionState (needle_insertion_state.h), which also holds the
/// puncture / cut / slide state machine that finishStep runs; the geometry of the needle and of
/// the tissue is in needle_shaft.h and tissue_point_locator.h.
class NeedleInsertionConstraint : public BaseConstraint {
 public:
  using TissuePoint = components::TissuePoint;
  using ShaftPoint = components::ShaftPoint;
  using RowKind = NeedleRowKind;

  NeedleInsertionConstraint();
  void init() override;
  void bwdInit() override;
  void saveState(StateArchive& out) const override;
  void restoreState(const StateArchive& in) override;
  void onBeginStep(double time, double dt) override;
  void buildConstraints(ConstraintSet& set) override;
  void finishStep(Index first_row, const Eigen::Ref<const Eigen::VectorXd>& lambda) override;

  /// The tissue's state (null before init).
  const MechanicalState<Vec3Types>* tissue() const { return tissue_; }
  /// Whether the tip has punctured the surface.
  bool punctured() const { return state_.punctured; }
  /// Whether the tip, after puncturing, has come out through the tissue's far side (it is then
  /// free: no tip rows, no new shaft points, until it is pulled back in).
  bool tipOutside() const { return state_.tip_outside; }
  /// The last axial force of the puncture contact (N, in [0, punctureForce]), 0 once punctured.
  double contactForce() const { return state_.contact_lambda[0]; }
  /// Whether the tip, not yet through the surface, holds a material point of it (see above).
  bool inContact() const { return state_.anchored; }
  /// The last axial force of the tip row (cutting resistance, N, in [0, cuttingForce]).
  double cuttingResistance() const { return state_.tip_lambda[2]; }
  /// The last net force of all rows on the needle, N, world frame.
  const Vec3& needleForce() const { return state_.needle_force; }
  /// The last axial resistance: −a·needleForce(), N (positive when the tissue holds the needle
  /// back).
  double axialForce() const;
  /// The tip's current material point in the tissue (valid when punctured()).
  const TissuePoint& tipPoint() const { return state_.tip_point; }
  const std::vector<ShaftPoint>& shaftPoints() const { return state_.shaft; }
  /// The position of a tissue point at the tissue's current positions, m, world frame.
  Vec3 position(const TissuePoint& p) const { return locator_.position(p); }
  /// The rows of the last build, in order, one entry per point: its kind and number of rows
  /// (puncture: 3, axial then lateral; tip and shaft: 2 lateral rows then the axial one; the tip:
  /// only the axial one while the newest shaft point is less than pointSpacing/2 behind it).
  struct BuiltRows {
    RowKind kind;
    Index rows;
  };
  std::vector<BuiltRows> lastRows() const;

 private:
  /// The three rows of a tissue point held at needle point `np`: two lateral bilateral rows
  /// (unless `lateral` is false) and an axial threshold row.
  void addPointRows(ConstraintSet& set, Index base, RowKind kind, Index point,
                    const NeedlePoint& np, const TissuePoint& tp, double axial_threshold,
                    bool one_sided, bool lateral, const Vec3& warm);
  /// The puncture contact's three rows (when the tip axis meets the surface).
  void addPunctureRow(ConstraintSet& set, Index base);
  /// The axis the rows of a point on `element` take their directions from: the element's at
  /// the start of the step (its current one before the first step).
  Vec3 rowAxis(Index element) const;

  // Parameters.
  Link<BaseMechanicalState> needle_link_;
  Link<BaseMechanicalState> tissue_link_;
  Link<TopologyContainer> topology_;
  Data<double> puncture_force_;
  Data<double> cutting_force_;
  Data<double> friction_force_;
  Data<double> point_spacing_;
  Data<double> tip_friction_;
  Data<double> spread_radius_;
  MechanicalState<Rigid3Types>* needle_ = nullptr;
  MechanicalState<Vec3Types>* tissue_ = nullptr;
  NeedleShaft shaft_;           // the needle's geometry (bwdInit)
  TissuePointLocator locator_;  // the tissue's (bwdInit)

  NeedleInsertionState state_;
  std::vector<Vec3> step_axes_;   // each element's axis at the start of the step (onBeginStep)
  std::optional<Vec3> step_tip_;  // the tip at the start of the step, m (onBeginStep)
};

}  // namespace haystack::components
