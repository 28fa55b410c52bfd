#pragma once

// The static planner, phases 1–3 of the paper's §4.1 (docs/planning-static.md): the insertion
// zone (the skin points from which a straight path to the target is feasible), the cost map on
// it and its most interesting connected components, and a Nelder–Mead optimisation from each
// component. Its best plan IS_Sopt starts the deformable planners. Lengths in m, angles in rad.

#include <stdexcept>
#include <string>
#include <vector>

#include "plugins/planning/cost_terms.h"

namespace haystack::planning {

/// A plan that cannot be made, e.g. an empty insertion zone; the message says why.
class PlanningError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct StaticPlannerOptions {
  /// m, > 0: the skin is subdivided until its edges are shorter than this (the zone's samples
  /// are the vertices).
  double spacing = 0.003;
  /// Phase 2: at most this many components, each of at least max(min_component_samples,
  /// min_component_fraction · zone) samples, taken from at most max_region_fraction of the zone.
  int max_components = 5;
  int min_component_samples = 3;
  double min_component_fraction = 0.005;
  double max_region_fraction = 0.25;
  /// Phase 3 (Nelder–Mead over the entry's offset (u, w) in m and two angles in rad): the first
  /// simplex's steps, the stopping tolerances (f: best and worst vertices; x: a step's size in
  /// every variable) and the evaluation budget per component.
  double offset_step = 0.005;  // m
  double angle_step = 0.05;    // rad
  double f_tolerance = 1e-5;
  double x_tolerance = 1e-6;  // m and rad
  int max_evaluations = 400;
};

/// One point of the discretised skin, its straight path towards the target centre and, when the
/// path is feasible, its costs (phase 2).
struct ZoneSample {
  Vec3 point = Vec3::Zero();      // m, on the skin
  Vec3 direction = Vec3::Zero();  // unit, towards C
  AblationZone ablation;  // at t* (ablation.depth is the path's depth); 0 if the incidence fails
  std::optional<ConstraintViolation> violation;
  CostTerms terms;  // phase 2; all 1 for an infeasible sample
  bool feasible() const { return !violation.has_value(); }
};

/// How many samples a way of failing removed (ConstraintViolation::tally).
struct ConstraintTally {
  StrictConstraint constraint = StrictConstraint::kTipInTarget;
  std::string obstacle;
  bool crossed = false;
  std::string tally;  // "cross a bone (/Ribs/surface)"
  int samples = 0;
};

/// Phase 1: the skin within max_depth of C, subdivided, and each vertex's straight path.
struct InsertionZone {
  std::vector<ZoneSample> samples;       // the vertices within reach
  std::vector<Index> neighbour_start;    // (samples + 1): CSR offsets into neighbours
  std::vector<Index> neighbours;         // the subdivided skin's edges between samples
  std::vector<Triangle> triangles;       // the subdivided skin's triangles between samples
  std::vector<ConstraintTally> removed;  // by decreasing count
  int feasible = 0;
  double seconds = 0;  // phase 1's wall time

  /// The samples next to sample i.
  std::vector<Index> neighboursOf(Index i) const {
    return {neighbours.begin() + neighbour_start[i], neighbours.begin() + neighbour_start[i + 1]};
  }
};

/// A connected component of {P : f(P) <= f_min + ε1} on the samples' graph.
struct ZoneComponent {
  std::vector<Index> samples;      // indices into InsertionZone::samples
  Vec3 barycentre = Vec3::Zero();  // m, the samples' mean
  Vec3 start = Vec3::Zero();       // m, the barycentre projected on the skin
  Index best_sample = 0;
  double best_f = 1;
};

/// Phase 2's selection: ε1 and the components it gives, best first.
struct ComponentSelection {
  double f_min = 1;
  double epsilon1 = 0;                    // the selected set is {f <= f_min + epsilon1}
  int selected = 0;                       // samples in it
  int min_size = 0;                       // the smallest component counted
  std::vector<ZoneComponent> components;  // by increasing best_f
  double seconds = 0;                     // the cost map's and the selection's wall time
};

/// Phase 3 from one component.
struct ComponentOptimum {
  Vec3 start = Vec3::Zero();      // m: where Nelder–Mead started
  bool from_best_sample = false;  // the barycentre's path was infeasible: started at the best
  PathEvaluation initial;         // the straight path from `start` towards C
  PathEvaluation optimum;         // the best found
  std::vector<double> x;          // (u, w, α, β) at the optimum: m, m, rad, rad
  int evaluations = 0;
  std::string stop_reason;
};

/// The static plan.
struct StaticPlan {
  InsertionZone zone;
  ComponentSelection selection;
  std::vector<ComponentOptimum> optima;  // one per component, in the components' order
  int best = -1;                         // index into optima of IS_Sopt
  int evaluations = 0;                   // paths evaluated in phase 3
  double optimisation_seconds = 0;
  double seconds = 0;      // the whole plan's wall time
  double cpu_seconds = 0;  // and its processor time (the machine may be shared)

  const ComponentOptimum& bestOptimum() const { return optima.at(static_cast<std::size_t>(best)); }
  /// IS_Sopt.
  const InsertionSettings& bestSettings() const { return bestOptimum().optimum.settings; }
};

/// Phase 1. Throws PlanningError when no sample is feasible, naming what removed them.
InsertionZone computeInsertionZone(const StaticEnvironment& environment,
                                   const StaticPlannerOptions& options = {});
/// Phase 2's cost map: the terms of every feasible sample.
void computeCostMap(const StaticEnvironment& environment, InsertionZone& zone);
/// Phase 2's components (the zone's costs must be computed). Sweeps the feasible samples in
/// increasing f, joining each to its neighbours already swept (union–find), and counts the
/// components of at least min_size samples after each distinct f: ε1 is the smallest that gives
/// the largest count up to max_components while the swept set is at most max_region_fraction of
/// the zone (docs/planning-static.md). Barycentres are projected with `space`.
ComponentSelection selectComponents(const InsertionZone& zone, const PlanningSpace& space,
                                    const StaticPlannerOptions& options = {});
/// Phase 3 from `start` (on the skin): Nelder–Mead over (u, w, α, β), the entry
/// projectOnSkin(start + u e1 + w e2) ((e1, e2) the skin's tangent plane at start) and the
/// direction towards C from that entry turned by α about one axis across it and β about the
/// other; f = 1 when infeasible; depth t* each time. `fallback` (a feasible entry) is used
/// instead of start when start's straight path is infeasible.
ComponentOptimum optimiseFrom(const StaticEnvironment& environment, const Vec3& start,
                              const Vec3& fallback, const StaticPlannerOptions& options = {});
/// Where phase 3's variables are measured from: a skin point and its tangent plane.
struct EntryFrame {
  Vec3 origin = Vec3::Zero();                   // m, on the skin
  Vec3 normal = Vec3::UnitZ();                  // the skin's outward normal there
  Vec3 e1 = Vec3::UnitX(), e2 = Vec3::UnitY();  // unit, tangent, e1 × e2 = normal
};
EntryFrame entryFrame(const StaticEnvironment& environment, const Vec3& on_skin);
/// The entry and direction of x = (u, w, α, β) in the frame (see optimiseFrom); depth t*.
InsertionSettings settingsFromVariables(const StaticEnvironment& environment,
                                        const EntryFrame& frame, const std::vector<double>& x);

/// Phases 1–3.
StaticPlan planStatic(const StaticEnvironment& environment,
                      const StaticPlannerOptions& options = {});

}  // namespace haystack::planning
