#pragma once

#include <vector>

#include <Eigen/Core>

#include "framework/base_constraint_correction.h"
#include "framework/base_linear_solver.h"
#include "framework/base_ode_solver.h"
#include "framework/data.h"
#include "framework/link.h"

namespace haystack::components {

/// The response of an implicitly integrated object to constraint forces, from its own linear
/// solver (SOFA's LinearSolverConstraintCorrection): with A the last step's system matrix,
/// W += h² H A⁻¹ Hᵀ, built by the solver's back-substitutions for the constrained rows only
/// (a direct solver's triangular solves on all the rows at once; A⁻¹ is never formed), and the
/// correction
/// Δv = h A⁻¹ Hᵀ λ, Δx = h Δv. An object with no force on its rows does not move (nothing is
/// solved).
///
/// With an iterative solver, W comes from its preconditioner's factorisation (cheap,
/// approximate) and the correction from the solver itself (accurate), so the rows do not move
/// by exactly W λ. Then, when the object has at most `solverRows` rows, the correction solves
/// A U = Hᵀ with the solver once per row (m solves) instead of once for Hᵀ λ: the motion is
/// h² U λ as accurate as before, and improveCompliance() replaces the object's part of W by
/// h² H U, which is what the rows then move by, so one refinement pass of the animation loop
/// makes the rows agree with W λ (each later correction is h² U Δλ, no solve). When the rows
/// carried a force in the last step, U is computed in addCompliance() already and W is h² H U
/// from the start: no refinement pass. The cost is m accurate solves per step while the rows
/// carry a force, against one plus one per refinement pass otherwise. With more rows, the
/// animation loop's refinement passes (one accurate solve each) remove what they can.
class LinearSolverConstraintCorrection : public BaseConstraintCorrection {
 public:
  LinearSolverConstraintCorrection();
  void init() override;
  BaseMechanicalState* state() const override { return state_.get(); }
  void addCompliance(const ConstraintJacobian& h, Eigen::MatrixXd& w) override;
  void applyCorrection(const ConstraintJacobian& h, const Eigen::VectorXd& lambda,
                       Eigen::VectorXd& row_motion) override;
  bool improveCompliance(const ConstraintJacobian& h, Eigen::MatrixXd& w) override;
  /// State: whether this step's and the last step's rows carried a force (which decides how W
  /// is built next). The step's rows, W block and columns are rebuilt by the next
  /// addCompliance() before they are read: dropped on restore.
  void saveState(StateArchive& out) const override;
  void restoreState(const StateArchive& in) override;

 private:
  BaseLinearSolver* linearSolver() const;
  /// columns_ = A⁻¹ hs_ᵀ: a solve per row with `solver`, all the rows side by side.
  bool solvePerRow(BaseLinearSolver& solver);
  /// Forgets the step's rows, W block and columns.
  void clearStep();
  /// H of the state embedded in the ODE system's DoFs, rows restricted to `rows`.
  Eigen::SparseMatrix<double, Eigen::RowMajor> systemRows(const ConstraintJacobian& h,
                                                          std::vector<int>& rows) const;

  Data<int> solver_rows_;
  Link<BaseMechanicalState> state_;
  Link<BaseOdeSolver> ode_solver_;
  Link<BaseLinearSolver> linear_solver_;

  // This step's rows (from addCompliance) and what was added to W for them.
  std::vector<int> rows_;
  Eigen::SparseMatrix<double, Eigen::RowMajor> hs_;  // (rows_ x system DoFs)
  Eigen::MatrixXd added_;                            // (rows_ x rows_), m/N
  bool approximate_ = false;  // added_ came from a factorisation other than the solver's
  // U = A⁻¹ hsᵀ by the linear solver, (system DoFs x rows_), when computed this step.
  Eigen::MatrixXd columns_;
  bool has_columns_ = false;
  bool replaced_ = false;  // added_ is h² hs U now
  bool forced_ = false;    // this step's rows carried a force
  bool forced_last_step_ = false;
};

}  // namespace haystack::components
