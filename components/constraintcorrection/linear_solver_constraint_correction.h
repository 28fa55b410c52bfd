#pragma once

#include <vector>

#include <Eigen/Core>

#include "framework/base_constraint_correction.h"
#include "framework/base_linear_solver.h"
#include "framework/base_ode_solver.h"
#include "framework/link.h"

namespace haystack::components {

/// The response of an implicitly integrated object to constraint forces, from its own linear
/// solver (SOFA's LinearSolverConstraintCorrection): with A the last step's system matrix,
/// W += h² H A⁻¹ Hᵀ, built by the solver's back-substitutions for the constrained rows only
/// (a direct solver's sparse triangular solves; A⁻¹ is never formed), and the correction
/// Δv = h A⁻¹ Hᵀ λ, Δx = h Δv. With an iterative solver, W comes from its preconditioner's
/// factorisation (cheap, approximate) and the correction from the solver itself (accurate), so
/// the motion is right and the constraints hold to the accuracy of W; the animation loop's
/// refinement passes then remove what is left.
class LinearSolverConstraintCorrection : public BaseConstraintCorrection {
 public:
  LinearSolverConstraintCorrection();
  void init() override;
  BaseMechanicalState* state() const override { return state_.get(); }
  void addCompliance(const ConstraintJacobian& h, Eigen::MatrixXd& w) override;
  void applyCorrection(const ConstraintJacobian& h, const Eigen::VectorXd& lambda,
                       Eigen::VectorXd& row_motion) override;

 private:
  /// H of the state embedded in the ODE system's DoFs, rows restricted to `rows`.
  Eigen::SparseMatrix<double, Eigen::RowMajor> systemRows(const ConstraintJacobian& h,
                                                          std::vector<int>& rows) const;

  Link<BaseMechanicalState> state_;
  Link<BaseOdeSolver> ode_solver_;
  Link<BaseLinearSolver> linear_solver_;
};

}  // namespace haystack::components
