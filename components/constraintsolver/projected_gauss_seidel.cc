#include "components/constraintsolver/projected_gauss_seidel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "framework/error.h"

namespace haystack::components {

namespace {

/// Checks that the problem is well formed and returns its largest block size.
int checkProblem(const ConstraintProblemView& problem) {
  const Eigen::Index n = problem.d_free.size();
  HAYSTACK_ASSERT(problem.W.rows() == n && problem.W.cols() == n,
                  "W is " + std::to_string(problem.W.rows()) + "x" +
                      std::to_string(problem.W.cols()) + " for " + std::to_string(n) +
                      " constraint rows");
  Eigen::Index rows = 0;
  int largest = 0;
  for (const auto& block : problem.blocks) {
    HAYSTACK_ASSERT(block != nullptr, "a constraint problem holds a null block");
    rows += block->size();
    largest = std::max(largest, block->size());
  }
  HAYSTACK_ASSERT(rows == n, "the constraint blocks cover " + std::to_string(rows) + " rows of " +
                                 std::to_string(n));
  return largest;
}

/// SOFA's error of one block update: |W_ll Δλ_l| for one row, Σ_l ‖(W_lm Δλ_m)_m‖₂ for more.
double blockError(const Eigen::Ref<const Eigen::MatrixXd>& w_block,
                  const Eigen::Ref<const Eigen::VectorXd>& change) {
  if (change.size() == 1) return std::abs(w_block(0, 0) * change[0]);
  double error = 0;
  for (Eigen::Index l = 0; l < change.size(); ++l) {
    error += w_block.row(l).transpose().cwiseProduct(change).norm();
  }
  return error;
}

}  // namespace

GaussSeidelResult solveProjectedGaussSeidel(const ConstraintProblemView& problem,
                                            Eigen::VectorXd& lambda, int max_iterations,
                                            double tolerance, double sor) {
  const int largest = checkProblem(problem);
  HAYSTACK_ASSERT(lambda.size() == problem.d_free.size(),
                  "the warm start has " + std::to_string(lambda.size()) + " forces for " +
                      std::to_string(problem.d_free.size()) + " constraint rows");
  HAYSTACK_ASSERT(max_iterations >= 0, "max_iterations is ≥ 0");
  HAYSTACK_ASSERT(tolerance >= 0, "the tolerance is ≥ 0");
  HAYSTACK_ASSERT(sor > 0 && sor < 2, "the SOR factor is in (0, 2)");

  GaussSeidelResult result;
  if (problem.blocks.empty()) {
    result.converged = true;
    return result;
  }
  result.residual = std::numeric_limits<double>::infinity();

  Eigen::Index row = 0;
  for (const auto& block : problem.blocks) {
    block->project(lambda.segment(row, block->size()));
    row += block->size();
  }
  Eigen::VectorXd d = problem.d_free;
  d.noalias() += problem.W * lambda;

  Eigen::VectorXd before(largest), change(largest);
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    double error = 0;
    row = 0;
    for (const auto& block : problem.blocks) {
      const int size = block->size();
      const auto w_block = problem.W.block(row, row, size, size);
      auto f = lambda.segment(row, size);
      before.head(size) = f;
      block->resolve(w_block, d.segment(row, size), f);
      if (sor != 1.0) {
        f = before.head(size) + sor * (f - before.head(size));
        block->project(f);
      }
      change.head(size) = f - before.head(size);
      if ((change.head(size).array() != 0).any()) {
        d.noalias() += problem.W.middleCols(row, size) * change.head(size);
        error += blockError(w_block, change.head(size));
      }
      row += size;
    }
    result.iterations = iteration + 1;
    result.residual = error;
    if (error < tolerance) {
      result.converged = true;
      break;
    }
  }
  return result;
}

Eigen::VectorXd computeViolations(const ConstraintProblemView& problem,
                                  const Eigen::VectorXd& lambda) {
  checkProblem(problem);
  HAYSTACK_ASSERT(lambda.size() == problem.d_free.size(), "one force per constraint row");
  Eigen::VectorXd d = problem.d_free;
  d.noalias() += problem.W * lambda;
  return d;
}

double complementarityResidual(const ConstraintProblemView& problem,
                               const Eigen::VectorXd& lambda) {
  const Eigen::VectorXd d = computeViolations(problem, lambda);
  double worst = 0;
  Eigen::Index row = 0;
  for (const auto& block : problem.blocks) {
    const int size = block->size();
    const auto w_block = problem.W.block(row, row, size, size);
    Eigen::VectorXd f = lambda.segment(row, size);
    block->resolve(w_block, d.segment(row, size), f);
    const Eigen::VectorXd moved = w_block * (f - lambda.segment(row, size));
    worst = std::max(worst, moved.cwiseAbs().maxCoeff());
    row += size;
  }
  return worst;
}

}  // namespace haystack::components
