#pragma once

#include <Eigen/Core>

#include "framework/base_linear_solver.h"
#include "framework/base_ode_solver.h"
#include "framework/data.h"
#include "framework/link.h"
#include "framework/mechanical_system.h"

namespace haystack::components {

/// Backward Euler with one linearisation per step (paper Eq. 9; SOFA's EulerImplicitSolver).
///
/// With K = ∂f/∂x, B = ∂f/∂v of the force fields, Rayleigh coefficients rm (rayleighMass) and
/// rs (rayleighStiffness), step h and τ = 1 (τ = 1/2 with `trapezoidalScheme`, SOFA's
/// trapezoidal rule), it solves
///   ((1 + τ h rm) M − τ h B − τ h (τ h + rs) K) dv = h (f − rm M v + (τ h + rs) K v)
/// then v ← v + dv and x ← x + h v. With `firstOrder` (a first-order system M ẋ = f, SOFA's
/// form) it solves (M − τ h K) v = f, then x ← x + h v. Fixed DoFs keep v = 0.
class EulerImplicitSolver : public BaseOdeSolver {
 public:
  EulerImplicitSolver();
  void init() override;
  void bwdInit() override;
  void solve(double dt) override;
  /// State: the last step's h, and so its operator's coefficients (the constraint corrections
  /// respond with them after the step). The vectors are scratch.
  void saveState(StateArchive& out) const override;
  void restoreState(const StateArchive& in) override;

  MechanicalSystem* system() override { return &system_; }
  BaseLinearSolver* linearSolver() override { return linear_solver_.get(); }
  /// Backward Euler: b = h (f + ...), x ← x + h v; first order: b = f (a force's factor 1).
  double velocityFactor() const override { return *first_order_ ? 1.0 : last_dt_; }
  double positionFactor() const override { return last_dt_; }

 private:
  Data<double> rayleigh_stiffness_;
  Data<double> rayleigh_mass_;
  Data<double> vdamping_;
  Data<bool> trapezoidal_;
  Data<bool> first_order_;
  Data<bool> solve_constraint_;
  /// The operator's coefficients (of M, B, K) for step h.
  void setOperator(double h);
  Link<BaseLinearSolver> linear_solver_;
  MechanicalSystem system_;
  // The last step's operator, kept alive: solvers may be asked to solve with it after the step
  // (constraint corrections).
  ProjectedMBKSystem matrix_{system_, 1.0, 0.0, 0.0};
  double last_dt_ = 0;  // s
  Eigen::VectorXd f_, v_, b_, tmp_, dv_;
};

}  // namespace haystack::components
