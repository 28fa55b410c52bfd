#pragma once

#include <Eigen/Core>

#include "framework/base_linear_solver.h"
#include "framework/data.h"

namespace haystack::components {

/// Conjugate gradient, matrix-free, with SOFA's stopping rules (CGLinearSolver), so that an
/// unconverged solve gives what SOFA gives: start from zero (or the last solution with
/// warmStart), stop after `iterations`, or when |r|/|b| ≤ tolerance, or when |pᵀAp| ≤ threshold.
/// As in SOFA, the tolerance and threshold tests are skipped at the first iteration of the very
/// first solve.
class CGLinearSolver : public BaseLinearSolver {
 public:
  CGLinearSolver();
  void init() override;
  /// State: the last solution (warm start), the number of solves (the first is special), the
  /// last solve's figures. The operator is the caller's, given again before every solve.
  void saveState(StateArchive& out) const override;
  void restoreState(const StateArchive& in) override;
  void setSystem(const LinearSystem& system) override { system_ = &system; }
  bool solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) override;
  std::string lastSolveSummary() const override;

  int lastIterations() const { return last_iterations_; }
  /// |r|/|b| when the last solve stopped.
  double lastResidualRatio() const { return last_ratio_; }

 private:
  Data<int> iterations_;
  Data<double> tolerance_;
  Data<double> threshold_;
  Data<bool> warm_start_;
  const LinearSystem* system_ = nullptr;
  Eigen::VectorXd r_, p_, q_, last_x_;
  int solve_count_ = 0;
  int last_iterations_ = 0;
  double last_ratio_ = 0;
  const char* last_stop_ = "";
};

}  // namespace haystack::components
