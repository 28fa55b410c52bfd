#pragma once

#include <string>

#include <Eigen/Core>

#include "framework/base_linear_solver.h"
#include "framework/data.h"
#include "framework/link.h"

namespace haystack::components {

/// Preconditioned conjugate gradient (SOFA's PCGLinearSolver): products with the operator are
/// matrix-free, and the preconditioner is another linear solver (typically a SparseLDLSolver)
/// whose factorisation is refreshed only every `update_step` systems, and also after a solve that
/// needed more than `refresh_iterations` iterations (when set). Between refreshes the old
/// factorisation of a slowly changing matrix (a corotational organ) stays an excellent
/// preconditioner, so a few iterations reach the tolerance without paying a factorisation per step.
/// Stops when |r|/|b| ≤ tolerance, or |r| ≤ absoluteTolerance (when set), or after `iterations`;
/// lastResidualRatio() says where it stopped.
class PCGLinearSolver : public BaseLinearSolver {
 public:
  PCGLinearSolver();
  void init() override;
  /// State: the last solution (warm start), the refresh counters and flag, the last solve's
  /// figures. The preconditioner's factorisation is the preconditioner's state.
  void saveState(StateArchive& out) const override;
  void restoreState(const StateArchive& in) override;
  void setSystem(const LinearSystem& system) override;
  bool solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) override;
  /// Each column's iterations as solve()'s from zero (no warm start), side by side: one
  /// preconditioner solve per iteration for all the columns still above the tolerance. The
  /// figures of the last solve become the slowest column's.
  bool solveColumns(const Eigen::MatrixXd& b, Eigen::MatrixXd& x) override;
  std::string lastSolveSummary() const override;
  /// Constraint corrections use the preconditioner's A⁻¹ (SOFA's choice with a PCG): W and the
  /// corrective motion from one factorisation, consistent with each other.
  BaseLinearSolver* complianceSolver() override;

  int lastIterations() const { return last_iterations_; }
  double lastResidualRatio() const { return last_ratio_; }
  /// How many times the preconditioner was refreshed since init.
  int preconditionerRefreshes() const { return refreshes_; }

 private:
  Data<int> iterations_;
  Data<double> tolerance_;
  Data<double> absolute_tolerance_;
  Data<bool> use_preconditioner_;
  Data<int> update_step_;
  Data<int> refresh_iterations_;
  Data<bool> build_preconditioner_;
  Data<bool> warm_start_;
  Link<BaseLinearSolver> preconditioner_;
  const LinearSystem* system_ = nullptr;
  long systems_seen_ = 0;
  long since_refresh_ = 0;
  bool refresh_next_ = false;  // the last solve took more than refresh_iterations
  int refreshes_ = 0;
  int last_iterations_ = 0;
  double last_ratio_ = 0;
  /// PCG on every column of b side by side, from x (warm) or from zero; solve() is its one-column
  /// case.
  bool iterate(const Eigen::MatrixXd& b, Eigen::MatrixXd& x, bool warm);

  Eigen::VectorXd q_;         // scratch: the operator's product
  Eigen::VectorXd previous_;  // the last solution, for warmStart
};

}  // namespace haystack::components
