#pragma once

// DH (Hamzé et al. 2016, §5.3): Nelder–Mead's downhill simplex run directly on simulations, one
// per evaluation of the objective, over EX's (u, w, α, β) around the static plan
// (docs/planning-deformable.md).

#include "plugins/planning/candidate_evaluator.h"

namespace haystack::planning {

struct DownhillOptions {
  /// Simulations in all, the initial one included (>= 2: the simplex needs at least one).
  int max_simulations = 1000;
  /// NLopt's ftol_abs: the simplex stops when f of its best and worst vertices differ by less.
  double f_tolerance = 1e-3;
  /// The initial simplex's steps are these shares of EX's ranges (λ, floors as in EX).
  double step_share = 0.5;
  double lambda = 2;
  double min_translation = 0.002;           // m, > 0
  double min_angle = 0.017453292519943295;  // rad, > 0 (1 degree)
  /// The scale of the penalty of a candidate that misses by d (m, > 0): see downhillObjective.
  double miss_scale = 0.01;
};

/// What the simplex minimises for one simulated candidate: f when it reached the target (in
/// [0, 1]); 1 + d / (d + miss_scale) when it missed by d = |E_D − C_D|; 2 + d / (d + miss_scale)
/// when it hit an obstacle (with a path); 3 when it failed. Without the distance terms every
/// miss would be worth 1 and a simplex of misses would stop at once (NLopt's ftol_abs sees
/// equal f on all vertices).
double downhillObjective(const Evaluation& e, double miss_scale);

/// Plans from `static_plan` (IS_Sopt): simulates it, then minimises downhillObjective from
/// (u, w, α, β) = 0 with the depth offset fixed at the initial axial miss. Throws
/// std::invalid_argument on bad options.
DeformablePlan planDownhill(CandidateEvaluator& evaluator, const PlanningSpace& space,
                            const InsertionSettings& static_plan, const DownhillOptions& options,
                            const ProgressCallback& progress = {});

}  // namespace haystack::planning
