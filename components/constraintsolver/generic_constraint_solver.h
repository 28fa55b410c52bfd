#pragma once

#include <string>

#include "components/constraintsolver/projected_gauss_seidel.h"
#include "framework/base_constraint_solver.h"
#include "framework/data.h"

namespace haystack::components {

/// Projected block Gauss-Seidel on the constraint rows of a step (SOFA's GenericConstraintSolver,
/// renamed BlockGaussSeidelConstraintSolver in recent SOFA): warm-started from the constraints'
/// own guesses (their forces of the last step), it sweeps at most maxIterations times and stops
/// when the summed change of the violations over a sweep falls under tolerance (m; multiplied by
/// the number of rows when scaleTolerance is set, as SOFA does). A regularizationTerm ε adds ε to
/// W's diagonal (a small compliance in series with every row): nearly redundant rows, such as two
/// points of a needle path in one tetrahedron, then converge in a few sweeps instead of stalling,
/// at the price of a violation of at most ε λ per row.
///
/// refineAfter K > 0: the sweeps go in rounds of K; after each round that has not converged, an
/// active-set solve of the box rows (active_set_refinement.h) replaces the slow tail of the
/// sweeps, and the next round starts from its forces (its first sweep then checks the solution:
/// its error is the tolerance's measure; a sliding contact held by one refinement may stick in
/// the next). Nearly redundant rows, which stall Gauss-Seidel for hundreds of sweeps, cost it
/// nothing.
class GenericConstraintSolver : public BaseConstraintSolver {
 public:
  GenericConstraintSolver();
  void init() override;
  /// State: the last result and the unconverged steps' count and largest error (the warning is
  /// given at the first). The warm start is the constraints' (their forces of the last step).
  void saveState(StateArchive& out) const override;
  void restoreState(const StateArchive& in) override;
  bool solveConstraints(const Eigen::MatrixXd& w, const ConstraintSet& set,
                        Eigen::VectorXd& lambda) override;
  std::string lastSolveSummary() const override;
  const GaussSeidelResult& lastResult() const { return last_; }
  /// Whether the last solve used the active-set refinement, and whether it settled.
  bool lastRefined() const { return last_refined_; }
  bool lastRefinementExact() const { return last_refinement_exact_; }
  /// Steps since init (or the restored state's) whose sweeps stopped at maxIterations, unconverged.
  long unconvergedSteps() const { return unconverged_steps_; }
  /// The largest final error of those steps (m; 0 when there were none).
  double largestUnconvergedError() const { return largest_unconverged_error_; }

 private:
  Data<int> max_iterations_;
  Data<double> tolerance_;
  Data<double> sor_;
  Data<bool> scale_tolerance_;
  Data<bool> warm_start_;
  Data<bool> allow_unconverged_;
  Data<double> regularization_;
  Data<int> refine_after_;
  Eigen::MatrixXd regularized_;  // W + εI, when ε > 0
  GaussSeidelResult last_;
  bool last_refined_ = false;
  bool last_refinement_exact_ = false;
  long unconverged_steps_ = 0;
  double largest_unconverged_error_ = 0;  // m
};

}  // namespace haystack::components
