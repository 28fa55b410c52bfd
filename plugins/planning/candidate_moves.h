#pragma once

// What the three deformable planners (Haystack, EX, DH; docs/planning-deformable.md) share: the
// paper's displacement formulas (§4.2.2), the depth rule, the (u, w, α, β) chart of EX and DH
// around the static plan, the choice of the best candidate and the recording of a plan's
// simulations. Lengths in m, angles in rad, world frame.

#include <chrono>
#include <string>
#include <vector>

#include "plugins/planning/candidate_evaluator.h"

namespace haystack::planning {

/// Depths below this are raised to it (m): a depth offset must not pull the tip out of the body.
inline constexpr double kMinimumDepth = 0.001;

/// An orthonormal frame (e1, e2, n) of the skin's tangent plane: e1 × e2 = n.
struct TangentFrame {
  Vec3 e1 = Vec3::UnitX();
  Vec3 e2 = Vec3::UnitY();
};
/// A deterministic tangent frame for a unit normal: e1 is the world x axis (the y axis when the
/// normal is near x) made orthogonal to the normal.
TangentFrame tangentFrame(const Vec3& unit_normal);

/// v turned by `angle` (rad) about the unit `axis` (right-hand rule).
Vec3 rotateAbout(const Vec3& v, const Vec3& axis, double angle);

/// The oriented angle E P C (paper §4.2.2): θ >= 0 about the unit axis (E − P) × (C − P), so that
/// turning E − P by θ about the axis gives the direction of C − P. θ = 0 (axis z) when the
/// points are aligned or coincide.
struct OrientedAngle {
  double angle = 0;  // rad, in [0, pi]
  Vec3 axis = Vec3::UnitZ();
};
OrientedAngle orientedAngle(const Vec3& e, const Vec3& p, const Vec3& c);

/// True when an evaluation carries a deformed path and target to move from (E_D, C_D and T_D):
/// it was not a failed simulation.
bool hasGeometry(const Evaluation& e);

/// The needle's unit direction at E_D: the direction of the segment of T_D nearest E_D (the last
/// one when E_D is the tip); the insertion direction when T_D has fewer than two points.
Vec3 needleDirectionAt(const Evaluation& e);

/// The axial part of the miss, a = (C_D − E_D) · t with t = needleDirectionAt(e) (m): > 0 when
/// the target lies beyond the tip; 0 when the evaluation has no geometry.
double axialMiss(const Evaluation& e);

/// The depth rule: space.plannedDepth(entry, direction) + offset (m), at least kMinimumDepth.
double candidateDepth(const PlanningSpace& space, const Vec3& entry, const Vec3& direction,
                      double offset);

/// The two candidates of Haystack's compute_displacements(x_i, v_i, p) from the simulation
/// `current` of (x_i, v_i): the translation (projectOnSkin(x_i + p (C_D − E_D)), v_i) and the
/// rotation (x_i, v_i turned by p θ, θ = orientedAngle(E_D, x_i, C_D)); both at the depth offset
/// `offset` + p · axialMiss(current).
struct Displacements {
  InsertionSettings translation;
  InsertionSettings rotation;
  double offset = 0;  // m, the depth offset of both
};
Displacements computeDisplacements(const PlanningSpace& space, const Evaluation& current,
                                   double offset, double p);

/// EX's and DH's search ranges around the static plan (§5.3), from its simulation: a translation
/// range λ |C_D − C| and an angle range λ θ (θ = orientedAngle(E_D, x_S, C_D)), each at least
/// its floor (the floors alone when the simulation has no geometry).
struct SearchRanges {
  double translation = 0;  // m
  double angle = 0;        // rad
};
SearchRanges searchRanges(const Evaluation& initial, double lambda, double min_translation,
                          double min_angle);

/// The (u, w, α, β) chart of EX and DH around a static plan (x_S, v_S): entry =
/// projectOnSkin(x_S + u e1 + w e2), (e1, e2) the tangent frame of the skin at x_S; direction =
/// v_S turned by α about e1, then by β about e2; depth by the depth rule with a fixed offset.
struct SkinChart {
  InsertionSettings origin;  // IS_Sopt
  TangentFrame frame;        // at origin.entry
  double depth_offset = 0;   // m
};
SkinChart skinChart(const PlanningSpace& space, const InsertionSettings& origin,
                    double depth_offset);
/// The chart's insertion settings at u, w (m), α, β (rad).
InsertionSettings chartPoint(const PlanningSpace& space, const SkinChart& chart, double u, double w,
                             double alpha, double beta);

/// The index in `evaluations` of the best one: the reached candidate of least f (the earliest of
/// equals), else the one of least distance_to_centre among those that neither failed nor hit an
/// obstacle, else 0. -1 when there are none.
int bestIndex(const std::vector<Evaluation>& evaluations);

/// |E_D − C_D| of a candidate that may count as progress towards the target (m); infinite when it
/// failed, hit an obstacle or has no geometry.
double trackingDistance(const Evaluation& e);

/// evaluator.evaluate(candidates), checked to give one evaluation per candidate
/// (std::runtime_error otherwise: a broken evaluator, not a failed candidate).
std::vector<Evaluation> evaluateChecked(CandidateEvaluator& evaluator,
                                        const std::vector<InsertionSettings>& candidates);

/// Records a plan's simulations as they come back: numbers them 1..n, stamps phase and
/// iteration, reports progress after each, and closes the plan (best, simulations, time).
class PlanRecorder {
 public:
  PlanRecorder(std::string method, ProgressCallback progress);
  /// Appends a batch's evaluations (in order) and reports each.
  void record(std::vector<Evaluation> batch, const std::string& phase, int iteration);
  const std::vector<Evaluation>& evaluations() const { return plan_.evaluations; }
  int simulations() const { return static_cast<int>(plan_.evaluations.size()); }
  /// The least f so far (1 when nothing reached the target).
  double bestF() const { return best_f_; }
  /// The finished plan: initial = the first evaluation, best by bestIndex.
  DeformablePlan finish(std::string stop_reason);

 private:
  DeformablePlan plan_;
  ProgressCallback progress_;
  double best_f_ = 1;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace haystack::planning
