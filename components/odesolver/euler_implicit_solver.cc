#include "components/odesolver/euler_implicit_solver.h"

#include <cmath>

#include "framework/node.h"
#include "framework/timing.h"

namespace haystack::components {

EulerImplicitSolver::EulerImplicitSolver()
    : rayleigh_stiffness_(this, "rayleighStiffness", 0.0, "s",
                          "Rayleigh damping proportional to stiffness (rs in B = −rm M + rs K)",
                          check::nonNegativeNumber),
      rayleigh_mass_(this, "rayleighMass", 0.0, "1/s", "Rayleigh damping proportional to mass",
                     check::nonNegativeNumber),
      vdamping_(this, "vdamping", 0.0, "1/s", "velocity decay: v ← v exp(−h vdamping) per step",
                check::nonNegativeNumber),
      trapezoidal_(this, "trapezoidalScheme", false, "",
                   "SOFA's trapezoidal rule: τ = 1/2 in the operator and the stiffness term"),
      first_order_(this, "firstOrder", false, "",
                   "a first-order system M dx/dt = f (backward Euler on x only), as SOFA's"),
      solve_constraint_(this, "solveConstraint", false, "",
                        "SOFA's constraint solve inside the ODE step (not supported: use a "
                        "FreeMotionAnimationLoop)"),
      linear_solver_(this, "linearSolver", "linear solver",
                     "the linear solver (default: the one in this node)") {}

void EulerImplicitSolver::setOperator(double h) {
  const double tau = *trapezoidal_ ? 0.5 : 1.0;
  if (h <= 0)
    matrix_.setCoefficients(1.0, 0.0, 0.0);
  else if (*first_order_)
    matrix_.setCoefficients(1.0, 0.0, -tau * h);
  else
    matrix_.setCoefficients(1.0 + tau * h * *rayleigh_mass_, -tau * h,
                            -tau * h * (tau * h + *rayleigh_stiffness_));
}

void EulerImplicitSolver::init() {
  last_dt_ = 0;
  matrix_.setCoefficients(1.0, 0.0, 0.0);
  if (*solve_constraint_)
    error(solve_constraint_,
          "not supported: constraints are solved by a FreeMotionAnimationLoop here");
  if (!linear_solver_) {
    linear_solver_.set(node()->get<BaseLinearSolver>());
    if (!linear_solver_)
      error("no linear solver in this node (add a CGLinearSolver or SparseLDLSolver)");
  }
}

void EulerImplicitSolver::bwdInit() { system_.build(*node()); }

void EulerImplicitSolver::saveState(StateArchive& out) const { out.save(last_dt_); }

void EulerImplicitSolver::restoreState(const StateArchive& in) {
  in.restore(last_dt_);
  setOperator(last_dt_);
}

void EulerImplicitSolver::solve(double h) {
  last_dt_ = h;
  if (system_.numDofs() == 0) return;
  const double rm = *rayleigh_mass_;
  const double rs = *rayleigh_stiffness_;
  const double tau = *trapezoidal_ ? 0.5 : 1.0;

  TimingStats& timing = node()->timing();
  {
    ScopedTiming t(timing, "ode: forces and right-hand side");
    system_.computeForce(f_);
    system_.gather(DerivVec::kVelocity, v_);
    // b = h (f − rm M v + (τ h + rs) K v); the products vanish for a body at rest. First
    // order: b = f.
    if (*first_order_) {
      b_ = f_;
    } else if (v_.isZero(0)) {
      b_ = h * f_;
    } else {
      system_.applyMBK(v_, tmp_, -rm, 0.0, tau * h + rs);
      b_ = h * (f_ + tmp_);
    }
    system_.project(b_);
  }
  setOperator(h);
  dv_.setZero(system_.numDofs());
  {
    ScopedTiming t(timing, "linear solver: set system");
    linear_solver_->setSystem(matrix_);
  }
  {
    ScopedTiming t(timing, "linear solver: solve");
    if (!linear_solver_->solve(b_, dv_)) return;
  }
  ScopedTiming t(timing, "ode: integrate");

  // Second order: dv is the change of velocity; first order: the velocity itself.
  if (*first_order_)
    v_ = dv_;
  else
    v_ += dv_;
  system_.project(v_);
  if (*vdamping_ > 0) v_ *= std::exp(-h * *vdamping_);
  system_.scatter(DerivVec::kVelocity, v_);
  system_.addToPositions(v_, h);
}

}  // namespace haystack::components
