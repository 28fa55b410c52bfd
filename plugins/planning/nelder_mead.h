#pragma once

// Nelder–Mead downhill simplex (Nelder & Mead 1965) through NLopt's LN_NELDERMEAD, for the static
// planner's phase 3 and the DH reference method.

#include <functional>
#include <string>
#include <vector>

namespace haystack::planning {

struct NelderMeadOptions {
  /// The initial simplex: x0 and x0 + step_i e_i (one step per variable, non-zero).
  std::vector<double> initial_step;
  /// Bounds (empty: none); NLopt keeps the simplex inside them.
  std::vector<double> lower, upper;
  /// Stops when the f values of the simplex's best and worst vertices differ by less than this
  /// (NLopt's ftol_abs for Nelder–Mead); 0: off.
  double f_tolerance = 1e-3;
  /// Stops when a step moves every variable by less than this (NLopt's xtol_abs); 0: off.
  double x_tolerance = 0;
  /// Stops after this many evaluations of f (> 0).
  int max_evaluations = 1000;
};

struct NelderMeadResult {
  std::vector<double> x;  // the best point found
  double f = 0;           // f(x)
  int evaluations = 0;
  std::string stop_reason;  // "f tolerance", "x tolerance", "evaluation budget", ...
};

/// Minimises f from x0. f must not throw; a value it cannot compute should be returned as a large
/// finite number (the planners return 1, the worst cost, or more).
NelderMeadResult minimizeNelderMead(const std::function<double(const std::vector<double>&)>& f,
                                    const std::vector<double>& x0,
                                    const NelderMeadOptions& options);

}  // namespace haystack::planning
