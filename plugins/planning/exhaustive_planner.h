#pragma once

// EX (Hamzé et al. 2016, §5.3): the reference exhaustive search. One simulation of the static
// plan sets the search ranges; the rest of the budget goes to random candidates within them
// (docs/planning-deformable.md).

#include <cstdint>

#include "plugins/planning/candidate_evaluator.h"

namespace haystack::planning {

struct ExhaustiveOptions {
  /// Simulations in all, the initial one included (>= 1; 1 simulates only the static plan).
  int budget = 1000;
  /// λ: the ranges are λ times the target's movement and the angle E_D P_S C_D (> 0).
  double lambda = 2;
  /// Floors of the ranges, so that a target that hardly moves still gets a neighbourhood.
  double min_translation = 0.002;           // m, > 0
  double min_angle = 0.017453292519943295;  // rad, > 0 (1 degree)
  /// The samples' random sequence (std::mt19937_64).
  std::uint64_t seed = 1;
  /// A batch holds concurrency() · batch_factor candidates (>= 1).
  int batch_factor = 4;
};

/// Plans from `static_plan` (IS_Sopt): entry = projectOnSkin(x_S + u e1 + w e2) and direction =
/// v_S turned by α about e1 then β about e2, u, w uniform in [−Δx, Δx], α, β in [−Λ, Λ] (the
/// ranges of searchRanges in candidate_moves.h), drawn up front from the seed. Throws
/// std::invalid_argument on bad options (a budget of 0, ...).
DeformablePlan planExhaustive(CandidateEvaluator& evaluator, const PlanningSpace& space,
                              const InsertionSettings& static_plan,
                              const ExhaustiveOptions& options,
                              const ProgressCallback& progress = {});

}  // namespace haystack::planning
