#pragma once

// Haystack (Hamzé et al. 2016, §4.2.2, Algorithm 1): from the static plan IS_Sopt, track the
// deformed target with translations of the entry point and rotations of the direction until the
// needle's tip ends in it, then refine f with small such moves (docs/planning-deformable.md).

#include <vector>

#include "plugins/planning/candidate_evaluator.h"

namespace haystack::planning {

struct HaystackOptions {
  /// Iterations over both phases (Algorithm 1's i, not reset between them); each iteration
  /// simulates two candidates. >= 1.
  int iter_max = 30;
  /// Simulations in all, the initial one included (>= 1); an iteration needs two.
  int max_simulations = 100;
  /// ε2: refinement stops once an accepted improvement of f is below this (> 0).
  double improvement_tolerance = 1e-3;
  /// p of each phase (> 0): the share of the measured miss a move corrects.
  double p_tracking = 1;
  double p_refinement = 0.1;
  /// modify_p's search range (relative to the phase's p, > 0): after an iteration without
  /// improvement the next ones try p0 (1 + δ) and p0 / (1 + δ) for δ = δ0, 2 δ0, 4 δ0, ... up to
  /// δ_max (>= δ0); one more failure ends the phase.
  double range_start = 0.5;
  double range_max = 2;
};

/// The factors of p0 that modify_p tries, in order, after an iteration without improvement:
/// 1 + δ, 1 / (1 + δ) for δ = δ0, 2 δ0, ... <= δ_max. The phase ends when they are spent.
std::vector<double> searchRangeFactors(const HaystackOptions& options);

/// Plans from `static_plan` (IS_Sopt). Throws std::invalid_argument on bad options; failed or
/// infeasible candidates are recorded (f = 1) and the search goes on.
DeformablePlan planHaystack(CandidateEvaluator& evaluator, const PlanningSpace& space,
                            const InsertionSettings& static_plan, const HaystackOptions& options,
                            const ProgressCallback& progress = {});

}  // namespace haystack::planning
