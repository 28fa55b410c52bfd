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
/// rs (rayleighStiffness) and step h, it solves
///   ((1 + h rm) M − h B − h (h + rs) K) dv = h (f − rm M v + (h + rs) K v)
/// then v ← v + dv and x ← x + h v. Fixed DoFs keep v = 0.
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
  /// Backward Euler: b = h (f + ...), x ← x + h v.
  double velocityFactor() const override { return last_dt_; }
  double positionFactor() const override { return last_dt_; }

 private:
  Data<double> rayleigh_stiffness_;
  Data<double> rayleigh_mass_;
  Data<double> vdamping_;
  Link<BaseLinearSolver> linear_solver_;
  MechanicalSystem system_;
  // The last step's operator, kept alive: solvers may be asked to solve with it after the step
  // (constraint corrections).
  ProjectedMBKSystem matrix_{system_, 1.0, 0.0, 0.0};
  double last_dt_ = 0;  // s
  Eigen::VectorXd f_, v_, b_, tmp_, dv_;
};

}  // namespace haystack::components
