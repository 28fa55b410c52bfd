#pragma once

#include <string>

#include <Eigen/Core>

#include "framework/component.h"
#include "framework/constraint_set.h"

namespace haystack {

/// Finds the constraint forces λ (N) of one step from the compliance W (m/N) and the rows'
/// free violations and laws (SOFA's constraint solvers).
class BaseConstraintSolver : public Component {
 public:
  /// λ: in, the initial guess; out, the solution. False if it failed (reported as an error).
  virtual bool solveConstraints(const Eigen::MatrixXd& w, const ConstraintSet& set,
                                Eigen::VectorXd& lambda) = 0;
  /// Iterations and residual of the last solve, for logs and benchmarks.
  virtual std::string lastSolveSummary() const { return ""; }
};

}  // namespace haystack
