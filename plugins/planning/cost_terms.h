#pragma once

// The static planner's costs (f1, f2, f3 of Eq. 1) and strict constraints on the static anatomy
// G_S (docs/planning-static.md has the formulas and the reasons for them). Lengths in m, volumes
// in m³, angles in rad, world frame.

#include <optional>
#include <string>
#include <vector>

#include "plugins/planning/candidate_evaluator.h"
#include "plugins/planning/planning_types.h"
#include "plugins/planning/surface_queries.h"

namespace haystack::planning {

/// The volume a closed surface encloses and its centroid, from the signed tetrahedra it makes
/// with the origin. Either orientation: the volume is returned positive.
struct EnclosedVolume {
  Vec3 centroid = Vec3::Zero();  // m
  double volume = 0;             // m³, >= 0
  bool outward = true;           // whether the triangles are oriented outward
};
EnclosedVolume enclosedVolume(const std::vector<Vec3>& points,
                              const std::vector<Triangle>& triangles);

/// Unit vertex normals, the area-weighted mean of the incident triangles' normals, oriented as
/// the triangles are (zero at a vertex no triangle uses).
std::vector<Vec3> vertexNormals(const std::vector<Vec3>& points,
                                const std::vector<Triangle>& triangles);

/// A closed surface grown by margin (m, >= 0): each vertex moved out by margin along its
/// area-weighted normal (outward whatever the triangles' orientation). Not an exact offset
/// surface: its faces lie up to margin · (1 - cos θ) inside it, θ the spread of the normals.
TriangleSurface inflateSurface(const TriangleSurface& surface, double margin);

/// The ablation ellipsoid: its axis on the needle's line, semi-axes (k s, s, s) with k the
/// aspect, centred at origin + depth · direction.
struct AblationZone {
  double depth = 0;   // m: its centre's distance from the origin along the direction (t*)
  double radius = 0;  // m: s, the semi-axis across the needle; k s along it
  double volume = 0;  // m³: 4/3 π k s³
};

/// The smallest ablation ellipsoid along the line origin + t · direction (unit) that contains
/// every point q: s(t)² = max_q ((q - origin)·v - t)² / k² + r_q², r_q the distance of q from the
/// line, minimised over t. s(t)² is the max of parabolas with one curvature 1/k², so convex;
/// t* is found exactly by a cutting-plane method on the parabolas active at the ends of a
/// shrinking bracket (docs/planning-static.md), a few passes over the points. Thread-safe
/// (per-thread scratch). No points: a zero zone.
AblationZone fitAblationZone(const std::vector<Vec3>& points, const Vec3& origin,
                             const Vec3& direction, double aspect);
/// The smallest ablation ellipsoid centred at origin + depth · direction containing the points.
AblationZone ablationZoneAt(const std::vector<Vec3>& points, const Vec3& origin,
                            const Vec3& direction, double aspect, double depth);
/// f3 = 1 - V_Q / V (the healthy share of the ablated volume), in [0, 1].
double ablationCost(double target_volume, double ablation_volume);

/// f1, f2: clamp(1 - clearance / reach, 0, 1), clearance the distance of the needle's shaft from
/// the structure (m, >= 0), reach the distance beyond which nothing is gained (m, > 0).
double proximityCost(double clearance, double reach);

/// The strict constraints of a straight path, in the order the planner checks them.
enum class StrictConstraint {
  kIncidence,        // the needle within max_incidence of the skin's inward normal
  kMaxDepth,         // the tip no deeper than max_depth from the entry
  kTipInTarget,      // the tip inside the target
  kSkinCrossing,     // the path does not come back out through the skin
  kBoneClearance,    // no bone within needle_radius of the path
  kVesselClearance,  // no vessel within needle_radius of the path
  kOrganClearance,   // no other organ within needle_radius of the path
};
/// "incidence", "max depth", "tip in target", "skin", "bones", "vessels", "organs".
const char* constraintName(StrictConstraint constraint);

/// Why a path is not feasible: the first strict constraint it fails.
struct ConstraintViolation {
  StrictConstraint constraint = StrictConstraint::kTipInTarget;
  std::string obstacle;       // the surface's name for the clearance and skin constraints, else ""
  bool crossed = false;       // the path's axis crosses the surface (else it passes too near it)
  Vec3 where = Vec3::Zero();  // m: the contact on the path, the tip or the entry
  double value = 0;           // what was measured: the depth (m), the angle (rad), the distance (m)
  std::string message;        // a sentence, e.g. "crosses a bone (/Ribs/surface) at (...) mm"
  /// What paths failing this way have in common, for a tally: "cross a bone (/Ribs/surface)",
  /// "pass within 0.6 mm of a vessel (/Liver/PortalVein/surface)", "end outside the target".
  std::string tally;
};

/// A straight path evaluated on the static anatomy.
struct PathEvaluation {
  InsertionSettings settings;  // depth = t* (0 when the incidence fails: not computed)
  AblationZone ablation;
  std::optional<ConstraintViolation> violation;  // the first strict constraint failed
  CostTerms terms;                               // all 1 when infeasible (terms.total = f = 1)
  double vessel_clearance = kInfinity;  // m, shaft to the nearest vessel (infinite: beyond reach)
  double bone_clearance = kInfinity;    // m, shaft to the nearest bone (infinite: beyond reach)
  bool feasible() const { return !violation.has_value(); }
  double f() const { return terms.total; }
};

/// The static anatomy G_S with its indexes, the target's centre and the ablation set: evaluates
/// straight paths for the static planner and answers the deformable planners' PlanningSpace
/// questions. Immutable once built; its const methods may be called from several threads.
class StaticEnvironment : public PlanningSpace {
 public:
  /// Lengths the constraints use (m).
  static constexpr double kSkinIgnoredLength = 0.001;  // the skin-crossing test starts this deep

  /// Throws std::invalid_argument when the skin or the target has no triangles or the target
  /// encloses no volume.
  StaticEnvironment(PlanningGeometry geometry, PlanningParameters parameters);

  // PlanningSpace.
  Vec3 projectOnSkin(const Vec3& p) const override;
  /// Outward: away from the target's side, the same for either orientation of the skin's
  /// triangles (each connected piece of the skin is oriented consistently, then turned so that
  /// it faces away from the target centre; docs/planning-static.md). Interpolated from the
  /// vertex normals at the skin point nearest `on_skin`.
  Vec3 skinNormal(const Vec3& on_skin) const override;
  /// t*: the depth of the smallest ablation ellipsoid covering the target and its margin.
  double plannedDepth(const Vec3& entry, const Vec3& direction) const override;

  const PlanningGeometry& geometry() const { return geometry_; }
  const PlanningParameters& parameters() const { return parameters_; }
  /// C, the centroid of the target's enclosed volume (m).
  const Vec3& targetCentre() const { return target_volume_.centroid; }
  double targetVolume() const { return target_volume_.volume; }  // m³
  /// Q: the target inflated by the ablation margin, and its enclosed volume V_Q (m³).
  const TriangleSurface& ablationSet() const { return ablation_set_; }
  double ablationSetVolume() const { return ablation_set_volume_; }

  const SurfaceIndex& skinIndex() const { return skin_; }
  const SurfaceIndex& targetIndex() const { return target_; }
  /// The obstacles' indexes, in the order of the geometry's lists.
  const std::vector<SurfaceIndex>& boneIndexes() const { return bones_; }
  const std::vector<SurfaceIndex>& vesselIndexes() const { return vessels_; }
  const std::vector<SurfaceIndex>& organIndexes() const { return organs_; }

  /// The ablation zone of the straight path from entry along direction (unit), at t*.
  AblationZone ablationZone(const Vec3& entry, const Vec3& direction) const;
  /// The first strict constraint the straight path [entry, entry + depth · direction] fails,
  /// in StrictConstraint's order.
  std::optional<ConstraintViolation> checkConstraints(const Vec3& entry, const Vec3& direction,
                                                      double depth) const;
  /// The first of them, which needs no depth (checked first: it spares the ablation fit).
  std::optional<ConstraintViolation> checkIncidence(const Vec3& entry, const Vec3& direction) const;
  /// The others (depth onwards), for a path whose incidence was checked.
  std::optional<ConstraintViolation> checkAlongPath(const Vec3& entry, const Vec3& direction,
                                                    double depth) const;
  /// f1, f2, f3 and f of that path, constraints not checked; the clearances if wanted.
  CostTerms costs(const Vec3& entry, const Vec3& direction, const AblationZone& ablation,
                  double* vessel_clearance = nullptr, double* bone_clearance = nullptr) const;
  /// The straight path from entry along direction (normalised here) to t*: constraints, then
  /// costs when it is feasible; f = 1 when it is not.
  PathEvaluation evaluate(const Vec3& entry, const Vec3& direction) const;

 private:
  void orientSkin();

  PlanningGeometry geometry_;
  PlanningParameters parameters_;
  SurfaceIndex skin_, target_;
  std::vector<SurfaceIndex> bones_, vessels_, organs_;
  EnclosedVolume target_volume_;
  TriangleSurface ablation_set_;
  double ablation_set_volume_ = 0;
  std::vector<Vec3> skin_normals_;      // per skin vertex, unit, outward
  std::vector<signed char> skin_sign_;  // per skin triangle: -1 where it faces the target
};

}  // namespace haystack::planning
