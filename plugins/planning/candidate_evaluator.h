#pragma once

// How the deformable planners (Haystack, EX, DH) see the world: a candidate's insertion settings
// go in, its simulated and evaluated insertion comes out (docs/planning.md). The simulator on
// scene instances (InsertionSimulator) is one CandidateEvaluator; tests use cheap analytic ones.

#include <functional>
#include <string>
#include <vector>

#include "plugins/planning/planning_types.h"

namespace haystack::planning {

/// What a simulated insertion gives back, before it is evaluated (evaluateDeformed in
/// deformed_evaluation.h turns it into an Evaluation).
struct SimulatedInsertion {
  InsertionSettings settings;
  std::vector<Vec3> needle;   // the needle's axis at the end, base first (T_D), m, world frame
  PlanningGeometry deformed;  // G_D: target, vessels, organs as moved; skin and bones static
  std::string stop;           // the controller's status: "left target", "maximal depth", ...
  std::string hit_bone;       // non-empty when the controller stopped on a bone: what and where
  std::string failure;        // non-empty when the simulation failed or diverged: why
  int steps = 0;
  double setup_seconds = 0;       // restoring and editing the scene for this candidate
  double simulation_seconds = 0;  // stepping it
};

/// One candidate, simulated and evaluated on the deformed geometry.
struct Evaluation {
  InsertionSettings settings;
  Outcome outcome = Outcome::kFailed;
  std::string reason;       // why it missed, what it hit, why it failed ("" when reached)
  CostTerms terms;          // terms.total is f: 1 unless the target was reached safely
  Vec3 tip = Vec3::Zero();  // m, the needle's tip at the end
  Vec3 target_centre_before = Vec3::Zero();  // C: the target's centre before the insertion
  Vec3 target_centre_after = Vec3::Zero();   // C_D: after it
  Vec3 closest_on_path = Vec3::Zero();       // E_D: the point of the deformed path nearest C_D
  double distance_to_centre = kInfinity;     // m, |E_D - C_D|
  std::vector<Vec3> needle;       // T_D: the needle's axis inside and outside the body, base first
  int steps = 0;                  // time steps simulated
  double setup_seconds = 0;       // restoring and editing the scene for this candidate
  double simulation_seconds = 0;  // simulating the insertion
  // Filled by the planners:
  int index = 0;      // 1-based rank among the plan's simulations
  std::string phase;  // "initial", "tracking", "refinement", "sample", "simplex"
  int iteration = 0;  // the planner's iteration that proposed it

  double f() const { return terms.total; }
  bool reached() const { return outcome == Outcome::kReachedTarget; }
};

/// Simulates candidates. evaluate() may run them at once on several threads; its results come in
/// the order of the candidates and do not depend on how they were scheduled.
class CandidateEvaluator {
 public:
  virtual ~CandidateEvaluator() = default;
  virtual std::vector<Evaluation> evaluate(const std::vector<InsertionSettings>& candidates) = 0;
  /// How many candidates evaluate() can usefully run at once.
  virtual int concurrency() const { return 1; }
};

/// What the deformable planners need of the static anatomy: the skin to put entry points on,
/// and the static plan's depth rule.
class PlanningSpace {
 public:
  virtual ~PlanningSpace() = default;
  /// The skin point nearest to p (m, world frame).
  virtual Vec3 projectOnSkin(const Vec3& p) const = 0;
  /// The skin's outward unit normal at a point on it.
  virtual Vec3 skinNormal(const Vec3& on_skin) const = 0;
  /// The depth (m) the static plan gives a straight insertion from `entry` along `direction`:
  /// the one that minimises the ablation volume covering the static target and its margin.
  virtual double plannedDepth(const Vec3& entry, const Vec3& direction) const = 0;
};

/// What a planner reports as it goes (for a live progress line, LCM, logs).
struct PlanProgress {
  std::string method;  // "static", "hst", "dh", "ex"
  std::string phase;   // the method's phase, e.g. "tracking"
  int iteration = 0;
  int simulations = 0;               // so far
  double best_f = 1;                 // the best f so far
  const Evaluation* last = nullptr;  // the candidate just evaluated, when there is one
};
using ProgressCallback = std::function<void(const PlanProgress&)>;

/// The result of a deformable planner.
struct DeformablePlan {
  std::string method;  // "hst", "dh", "ex"
  Evaluation initial;  // the simulation of the static plan (T_D of IS_Sopt)
  Evaluation best;     // the best candidate found (T_Dopt), the initial one if none was better
  std::vector<Evaluation> evaluations;  // every simulation, in order (initial first)
  int simulations = 0;
  double seconds = 0;       // wall time of the deformable phase
  std::string stop_reason;  // why it stopped ("target reached and f improved by < 1e-3", ...)
};

}  // namespace haystack::planning
