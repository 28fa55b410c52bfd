#include "components/constraintsolver/generic_constraint_solver.h"

#include <algorithm>
#include <cmath>

#include "components/constraintsolver/active_set_refinement.h"

#include "framework/node.h"

namespace haystack::components {

namespace {

std::optional<std::string> relaxationFactor(const double& v) {
  if (v > 0 && v < 2) return std::nullopt;
  return "expected a factor in (0, 2)";
}

}  // namespace

GenericConstraintSolver::GenericConstraintSolver()
    : max_iterations_(this, "maxIterations", 1000, "1", "maximal number of Gauss-Seidel sweeps",
                      check::positiveInteger),
      tolerance_(this, "tolerance", 1e-3, "m",
                 "stop when a sweep changes the violations by less than this in sum",
                 check::nonNegativeNumber),
      sor_(this, "sor", 1.0, "1", "successive over-relaxation factor", relaxationFactor),
      scale_tolerance_(this, "scaleTolerance", true, "",
                       "multiply the tolerance by the number of rows (SOFA's default)"),
      warm_start_(this, "warmStart", true, "",
                  "start from the constraints' forces of the last step instead of zero"),
      allow_unconverged_(this, "allowUnconverged", true, "",
                         "accept the forces after maxIterations sweeps (with a warning once); "
                         "false: the step fails with an error"),
      regularization_(this, "regularizationTerm", 0.0, "m/N",
                      "added to the diagonal of the compliance W (nearly redundant rows)",
                      check::nonNegativeNumber),
      refine_after_(this, "refineAfter", 0, "1",
                    "after this many unconverged sweeps, solve the active set of the box rows "
                    "and frictional contacts exactly and sweep on from there (0: never)",
                    check::nonNegativeInteger) {
  addFieldAlias(&max_iterations_, "maxIt");
}

bool GenericConstraintSolver::solveConstraints(const Eigen::MatrixXd& w, const ConstraintSet& set,
                                               Eigen::VectorXd& lambda) {
  if (!*warm_start_) lambda.setZero(set.numRows());
  const double tolerance =
      *tolerance_ * (*scale_tolerance_ ? static_cast<double>(set.numRows()) : 1.0);
  const Eigen::MatrixXd* compliance = &w;
  if (*regularization_ > 0) {
    regularized_ = w;
    regularized_.diagonal().array() += *regularization_;
    compliance = &regularized_;
  }
  const ConstraintProblemView problem(*compliance, set.violations(), set.blocks());
  last_refined_ = last_refinement_exact_ = false;
  // Sweeps in rounds of refineAfter, each unconverged round finished by an active-set solve (the
  // sweeps after it check it; should it not have settled, the next round tries again from
  // there).
  const int round = *refine_after_ > 0 ? *refine_after_ : *max_iterations_;
  last_ = solveProjectedGaussSeidel(problem, lambda, std::min(round, *max_iterations_), tolerance,
                                    *sor_);
  while (!last_.converged && *refine_after_ > 0 && last_.iterations < *max_iterations_) {
    last_refined_ = true;
    last_refinement_exact_ = refineActiveSet(problem, lambda).exact;
    const GaussSeidelResult rest = solveProjectedGaussSeidel(
        problem, lambda, std::min(round, *max_iterations_ - last_.iterations), tolerance, *sor_);
    last_.iterations += rest.iterations;
    last_.residual = rest.residual;
    last_.converged = rest.converged;
  }
  if (!lambda.allFinite() || std::isnan(last_.residual)) {
    error("the constraint forces are not finite numbers after " + std::to_string(last_.iterations) +
          " sweeps (the compliance W or the violations hold a NaN or an infinity, or the solve "
          "diverged)");
    return false;
  }
  if (!last_.converged) {
    // Sweeps that leave the laws no closer to holding than no force at all: rows that contradict
    // each other (a point held at two places), which Gauss-Seidel only trades off, its forces
    // growing with every sweep.
    const double now = complementarityResidual(problem, lambda);
    const double without = complementarityResidual(problem, Eigen::VectorXd::Zero(lambda.size()));
    if (now > tolerance && now >= without) {
      error("the constraints cannot hold together: after " + std::to_string(last_.iterations) +
            " sweeps they are " + std::to_string(now) +
            " m from holding, no closer than with no constraint force (" + std::to_string(without) +
            " m): constraints that contradict each other, such as one point held at two places");
      return false;
    }
    if (!*allow_unconverged_) {
      error("Gauss-Seidel did not converge in " + std::to_string(*max_iterations_) +
            " sweeps (error " + std::to_string(last_.residual) + " m for a tolerance of " +
            std::to_string(tolerance) + " m)");
      return false;
    }
    largest_unconverged_error_ = std::max(largest_unconverged_error_, last_.residual);
    if (unconverged_steps_++ == 0)
      warning("Gauss-Seidel stopped unconverged after " + std::to_string(*max_iterations_) +
              " sweeps (error " + std::to_string(last_.residual) +
              " m); further such steps are counted, not reported");
  }
  return true;
}

void GenericConstraintSolver::init() {
  last_ = {};
  last_refined_ = last_refinement_exact_ = false;
  unconverged_steps_ = 0;
  largest_unconverged_error_ = 0;
}

void GenericConstraintSolver::saveState(StateArchive& out) const {
  out.save(last_);
  out.save(unconverged_steps_);
  out.save(largest_unconverged_error_);
}

void GenericConstraintSolver::restoreState(const StateArchive& in) {
  in.restore(last_);
  in.restore(unconverged_steps_);
  in.restore(largest_unconverged_error_);
}

std::string GenericConstraintSolver::lastSolveSummary() const {
  return "Gauss-Seidel: " + std::to_string(last_.iterations) + " sweeps, error " +
         std::to_string(last_.residual) + " m" + (last_.converged ? "" : " (unconverged)");
}

}  // namespace haystack::components
