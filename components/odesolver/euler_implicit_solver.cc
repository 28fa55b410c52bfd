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
      linear_solver_(this, "linearSolver", "linear solver",
                     "the linear solver (default: the one in this node)") {}

void EulerImplicitSolver::init() {
  last_dt_ = 0;
  matrix_.setCoefficients(1.0, 0.0, 0.0);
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
  const double h = last_dt_;
  if (h > 0) {
    matrix_.setCoefficients(1.0 + h * *rayleigh_mass_, -h, -h * (h + *rayleigh_stiffness_));
  } else {
    matrix_.setCoefficients(1.0, 0.0, 0.0);
  }
}

void EulerImplicitSolver::solve(double h) {
  last_dt_ = h;
  if (system_.numDofs() == 0) return;
  const double rm = *rayleigh_mass_;
  const double rs = *rayleigh_stiffness_;

  TimingStats& timing = node()->timing();
  {
    ScopedTiming t(timing, "ode: forces and right-hand side");
    system_.computeForce(f_);
    system_.gather(DerivVec::kVelocity, v_);
    // b = h (f − rm M v + (h + rs) K v); the products vanish for a body at rest.
    if (v_.isZero(0)) {
      b_ = h * f_;
    } else {
      system_.applyMBK(v_, tmp_, -rm, 0.0, h + rs);
      b_ = h * (f_ + tmp_);
    }
    system_.project(b_);
  }
  matrix_.setCoefficients(1.0 + h * rm, -h, -h * (h + rs));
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

  v_ += dv_;
  system_.project(v_);
  if (*vdamping_ > 0) v_ *= std::exp(-h * *vdamping_);
  system_.scatter(DerivVec::kVelocity, v_);
  system_.addToPositions(v_, h);
}

}  // namespace haystack::components
