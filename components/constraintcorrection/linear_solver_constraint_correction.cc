#include "components/constraintcorrection/linear_solver_constraint_correction.h"

#include "framework/mechanical_system.h"
#include "framework/node.h"
#include "framework/timing.h"

namespace haystack::components {

LinearSolverConstraintCorrection::LinearSolverConstraintCorrection()
    : state_(this, "mstate", "MechanicalObject", "the constrained state (default: the node's)"),
      ode_solver_(this, "ODESolver", "ODE solver",
                  "the implicit solver integrating it (default: the first found up the tree)"),
      linear_solver_(this, "linearSolver", "linear solver",
                     "whose factorisation gives A⁻¹ (default: the ODE solver's)") {}

void LinearSolverConstraintCorrection::init() {
  if (!state_) state_.set(node()->get<BaseMechanicalState>());
  if (!state_) error("no MechanicalObject in this node");
  if (!ode_solver_) ode_solver_.set(node()->get<BaseOdeSolver>(Search::kUp));
  if (!ode_solver_) {
    error("no ODE solver in this node or above (add an EulerImplicitSolver)");
    return;
  }
  if (!ode_solver_->system())
    error("attribute 'ODESolver': " + ode_solver_->describe() +
          " has no assembled system to respond with (use an EulerImplicitSolver)");
}

Eigen::SparseMatrix<double, Eigen::RowMajor> LinearSolverConstraintCorrection::systemRows(
    const ConstraintJacobian& h, std::vector<int>& rows) const {
  MechanicalSystem& system = *ode_solver_->system();
  const long offset = system.offset(state_.get());
  rows.clear();
  std::vector<Eigen::Triplet<double>> entries;
  for (int r = 0; r < h.outerSize(); ++r) {
    if (h.row(r).nonZeros() == 0) continue;
    const int compact = static_cast<int>(rows.size());
    rows.push_back(r);
    for (ConstraintJacobian::InnerIterator it(h, r); it; ++it)
      entries.emplace_back(compact, static_cast<int>(offset + it.col()), it.value());
  }
  Eigen::SparseMatrix<double, Eigen::RowMajor> out(static_cast<int>(rows.size()),
                                                   static_cast<int>(system.numDofs()));
  out.setFromTriplets(entries.begin(), entries.end());
  // Fixed DoFs do not move: their columns drop out of H.
  const auto& fixed = system.fixedMask();
  for (int r = 0; r < out.outerSize(); ++r)
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(out, r); it; ++it)
      if (fixed[static_cast<std::size_t>(it.col())]) it.valueRef() = 0;
  out.prune(0.0);
  return out;
}

void LinearSolverConstraintCorrection::addCompliance(const ConstraintJacobian& h,
                                                     Eigen::MatrixXd& w) {
  if (!ode_solver_ || !ode_solver_->system() || !state_) return;
  if (ode_solver_->system()->offset(state_.get()) < 0) {
    error("the state is not a DoF state of " + ode_solver_->describe() +
          " (constraints on mapped states are not supported yet)");
    return;
  }
  BaseLinearSolver* solver = linear_solver_ ? linear_solver_.get() : ode_solver_->linearSolver();
  if (!solver) return;
  solver = solver->complianceSolver();
  std::vector<int> rows;
  const auto hs = systemRows(h, rows);
  if (rows.empty()) return;
  const double factor = ode_solver_->velocityFactor() * ode_solver_->positionFactor();
  Eigen::MatrixXd local =
      Eigen::MatrixXd::Zero(static_cast<long>(rows.size()), static_cast<long>(rows.size()));
  ScopedTiming t(node()->timing(), "constraint correction: W");
  if (!solver->addJMInvJt(hs, factor, local)) return;
  for (std::size_t a = 0; a < rows.size(); ++a)
    for (std::size_t b = 0; b < rows.size(); ++b)
      w(rows[a], rows[b]) += local(static_cast<long>(a), static_cast<long>(b));
}

void LinearSolverConstraintCorrection::applyCorrection(const ConstraintJacobian& h,
                                                       const Eigen::VectorXd& lambda,
                                                       Eigen::VectorXd& row_motion) {
  if (!ode_solver_ || !ode_solver_->system() || !state_) return;
  BaseLinearSolver* solver = linear_solver_ ? linear_solver_.get() : ode_solver_->linearSolver();
  if (!solver) return;
  std::vector<int> rows;
  const auto hs = systemRows(h, rows);
  if (rows.empty()) return;
  ScopedTiming t(node()->timing(), "constraint correction: motion");
  Eigen::VectorXd compact(static_cast<long>(rows.size()));
  for (std::size_t a = 0; a < rows.size(); ++a) compact[static_cast<long>(a)] = lambda[rows[a]];
  MechanicalSystem& system = *ode_solver_->system();
  Eigen::VectorXd force = hs.transpose() * compact;
  system.project(force);
  Eigen::VectorXd dv;
  if (!solver->solve(force, dv)) return;
  dv *= ode_solver_->velocityFactor();
  system.project(dv);
  Eigen::VectorXd v;
  system.gather(DerivVec::kVelocity, v);
  v += dv;
  system.scatter(DerivVec::kVelocity, v);
  system.addToPositions(dv, ode_solver_->positionFactor());
  const Eigen::VectorXd moved = hs * (ode_solver_->positionFactor() * dv);
  for (std::size_t a = 0; a < rows.size(); ++a) row_motion[rows[a]] += moved[static_cast<long>(a)];
}

}  // namespace haystack::components
