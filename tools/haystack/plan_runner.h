#pragma once

// One plan of a scene with a PlanningProblem, as `haystack plan` and `haystack bench plan` run it
// (docs/planning.md): the static planner (phases 1-3), then a deformable method on simulated
// insertions; and what it writes: the JSON report, VTK files, pictures, 3D Slicer lines.

#include <cstdint>
#include <memory>
#include <string>

#include "framework/factory.h"
#include "framework/thread_pool.h"
#include "plugins/planning/candidate_evaluator.h"
#include "plugins/planning/cost_terms.h"
#include "plugins/planning/insertion_simulator.h"
#include "plugins/planning/static_planner.h"

namespace haystack::tools {

/// What to plan.
struct PlanRequest {
  std::string scene;           // the scene file
  std::string method = "hst";  // "static", "hst", "dh" or "ex"
  int threads = 0;             // 0: one per core
  int budget = -1;             // simulations, >= 1 (-1: the method's default)
  std::uint64_t seed = 1;      // EX's samples
  planning::ProgressCallback progress;
};

/// The methods' default simulation budgets: EX's 1000 samples (the paper's), and the most
/// simulations Haystack and DH may use.
inline constexpr int kExhaustiveBudget = 1000;
inline constexpr int kHaystackBudget = 100;
inline constexpr int kDownhillBudget = 1000;

/// A finished plan.
struct PlanRun {
  PlanRequest request;
  std::unique_ptr<planning::InsertionSimulator> simulator;
  std::unique_ptr<planning::StaticEnvironment> environment;
  planning::StaticPlan static_plan;
  /// The deformable method's plan; for "static", initial = best = the simulated static plan.
  planning::DeformablePlan plan;
  double load_seconds = 0;    // parsing the scene and making its first instance
  double static_seconds = 0;  // phases 1-3
  double seconds = 0;         // the whole plan
  int threads = 0;

  /// The planned insertion simulated again with the whole model kept at its end (for the VTK
  /// files and the pictures); made by replayPlanned() on first use.
  struct Replay {
    planning::SimulatedInsertion insertion;
    planning::ModelSnapshot model;
  };
  std::unique_ptr<Replay> replay;

  const planning::Evaluation& result() const { return plan.best; }
  /// The static plan's insertion simulated (T_D of IS_Sopt).
  const planning::Evaluation& staticSimulated() const { return plan.initial; }
};

/// The first part of a plan: loads the scene (its first instance), checks the problem and makes
/// the static plan (phases 1-3). Throws as runPlan().
PlanRun preparePlan(const PlanRequest& request, const Factory& factory);
/// The second part: the request's deformable method from the static plan, on the prepared
/// simulator (whose instances are reused: a benchmark runs several methods on one PlanRun).
void planDeformable(PlanRun& run);

/// Both. Throws InputError (a scene that does not load or has no PlanningProblem),
/// planning::PlanningError (a target outside the body, an empty insertion zone) or
/// std::invalid_argument (an unknown method, a budget below 1).
PlanRun runPlan(const PlanRequest& request, const Factory& factory);

/// The planned insertion simulated again (run.replay), made once. Its needle ends where the plan's
/// evaluation says, to the bit: a check of the simulation's repeatability.
const PlanRun::Replay& replayPlanned(PlanRun& run);

/// The JSON report of a plan: the request, the static phase (zone, components, optima), every
/// simulated candidate, the result and the costs.
void writePlanReport(const PlanRun& run, const std::string& path);
/// VTK files in `dir` (made if missing): the static model, the deformed model at the end of the
/// planned insertion (simulated again for it), the static straight trajectory, the planned one,
/// and the static plan's simulated one. Returns the number of files; prints nothing.
int writePlanVtk(PlanRun& run, const std::string& dir);
/// The static and planned trajectories as 3D Slicer lines (entry, tip) in `dir`.
void writePlanMarkups(const PlanRun& run, const std::string& dir);

/// The paper's names of an outcome for Table 2: "Hit target", "Miss target", "Hit obstacle",
/// "Failed".
const char* tableOutcome(planning::Outcome outcome);

}  // namespace haystack::tools
