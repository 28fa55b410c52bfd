#include "components/constraintcorrection/linear_solver_constraint_correction.h"

#include "framework/mechanical_system.h"
#include "framework/node.h"
#include "framework/timing.h"

namespace haystack::components {

LinearSolverConstraintCorrection::LinearSolverConstraintCorrection()
    : solver_rows_(this, "solverRows", 4, "1",
                   "with an iterative solver: up to this many rows, solve once per row with it "
                   "when the rows carry a force, so W and the motion agree (0: never)",
                   check::nonNegativeInteger),
      state_(this, "mstate", "MechanicalObject", "the constrained state (default: the node's)"),
      ode_solver_(this, "ODESolver", "ODE solver",
                  "the implicit solver integrating it (default: the first found up the tree)"),
      linear_solver_(this, "linearSolver", "linear solver",
                     "whose factorisation gives A⁻¹ (default: the ODE solver's)") {}

void LinearSolverConstraintCorrection::init() {
  clearStep();
  forced_ = forced_last_step_ = false;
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

BaseLinearSolver* LinearSolverConstraintCorrection::linearSolver() const {
  if (!ode_solver_) return nullptr;
  return linear_solver_ ? linear_solver_.get() : ode_solver_->linearSolver();
}

void LinearSolverConstraintCorrection::clearStep() {
  rows_.clear();
  hs_.resize(0, 0);
  added_.resize(0, 0);
  columns_.resize(0, 0);
  approximate_ = has_columns_ = replaced_ = false;
}

void LinearSolverConstraintCorrection::saveState(StateArchive& out) const {
  out.save(forced_);
  out.save(forced_last_step_);
}

void LinearSolverConstraintCorrection::restoreState(const StateArchive& in) {
  clearStep();
  in.restore(forced_);
  in.restore(forced_last_step_);
}

bool LinearSolverConstraintCorrection::solvePerRow(BaseLinearSolver& solver) {
  ScopedTiming s(node()->timing(), "constraint correction: solve per row");
  MechanicalSystem& system = *ode_solver_->system();
  // All the rows' solves at once (an iterative solver iterates them side by side). hs_ has no
  // fixed columns already; the solution's fixed DoFs are zeroed as project() would.
  if (!solver.solveColumns(Eigen::MatrixXd(hs_.transpose()), columns_)) return false;
  const auto& fixed = system.fixedMask();
  for (std::size_t i = 0; i < fixed.size(); ++i)
    if (fixed[i]) columns_.row(static_cast<Eigen::Index>(i)).setZero();
  has_columns_ = true;
  return true;
}

void LinearSolverConstraintCorrection::addCompliance(const ConstraintJacobian& h,
                                                     Eigen::MatrixXd& w) {
  clearStep();
  forced_last_step_ = forced_;
  forced_ = false;
  if (!ode_solver_ || !ode_solver_->system() || !state_) return;
  if (ode_solver_->system()->offset(state_.get()) < 0) {
    error("the state is not a DoF state of " + ode_solver_->describe() +
          " (constraints on mapped states are not supported yet)");
    return;
  }
  BaseLinearSolver* solver = linearSolver();
  if (!solver) return;
  BaseLinearSolver* compliance = solver->complianceSolver();
  hs_ = systemRows(h, rows_);
  if (rows_.empty()) return;
  const double factor = ode_solver_->velocityFactor() * ode_solver_->positionFactor();
  const auto m = static_cast<long>(rows_.size());
  added_ = Eigen::MatrixXd::Zero(m, m);
  ScopedTiming t(node()->timing(), "constraint correction: W");
  approximate_ = compliance != solver;
  if (approximate_ && forced_last_step_ && m <= *solver_rows_ && solvePerRow(*solver)) {
    // Forces on these rows last step, likely again: W as the rows will move, straight away.
    added_ = factor * (hs_ * columns_);
    replaced_ = true;
  } else if (!compliance->addJMInvJt(hs_, factor, added_)) {
    rows_.clear();
    return;
  }
  for (std::size_t a = 0; a < rows_.size(); ++a)
    for (std::size_t b = 0; b < rows_.size(); ++b)
      w(rows_[a], rows_[b]) += added_(static_cast<long>(a), static_cast<long>(b));
}

void LinearSolverConstraintCorrection::applyCorrection(const ConstraintJacobian& h,
                                                       const Eigen::VectorXd& lambda,
                                                       Eigen::VectorXd& row_motion) {
  if (!ode_solver_ || !ode_solver_->system() || !state_) return;
  BaseLinearSolver* solver = linearSolver();
  if (!solver) return;
  std::vector<int> rows;
  const auto hs = systemRows(h, rows);
  if (rows.empty()) return;
  Eigen::VectorXd compact(static_cast<long>(rows.size()));
  for (std::size_t a = 0; a < rows.size(); ++a) compact[static_cast<long>(a)] = lambda[rows[a]];
  // No force on this object's rows (a contact not touching yet): it does not move.
  if (compact.isZero(0)) return;
  ScopedTiming t(node()->timing(), "constraint correction: motion");
  MechanicalSystem& system = *ode_solver_->system();
  // The rows of addCompliance() (same step): U can be kept for the refinement passes.
  const bool same_rows = rows == rows_ && hs.nonZeros() == hs_.nonZeros() && (hs - hs_).norm() == 0;
  forced_ = true;
  if (same_rows && approximate_ && !has_columns_ && static_cast<long>(rows.size()) <= *solver_rows_)
    solvePerRow(*solver);
  Eigen::VectorXd dv;
  if (same_rows && has_columns_) {
    dv = columns_ * compact;
  } else {
    Eigen::VectorXd force = hs.transpose() * compact;
    system.project(force);
    if (!solver->solve(force, dv)) return;
  }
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

bool LinearSolverConstraintCorrection::improveCompliance(const ConstraintJacobian& /*h*/,
                                                         Eigen::MatrixXd& w) {
  if (!has_columns_ || replaced_) return false;
  // W's block becomes h² H U: what the rows move by for a force on them. Not symmetrised: U is
  // as accurate as the solver's tolerance, and the motion must agree with W exactly.
  const double factor = ode_solver_->velocityFactor() * ode_solver_->positionFactor();
  const Eigen::MatrixXd better = factor * (hs_ * columns_);
  for (std::size_t a = 0; a < rows_.size(); ++a)
    for (std::size_t b = 0; b < rows_.size(); ++b) {
      const auto ia = static_cast<long>(a), ib = static_cast<long>(b);
      w(rows_[a], rows_[b]) += better(ia, ib) - added_(ia, ib);
    }
  added_ = better;
  replaced_ = true;
  return true;
}

}  // namespace haystack::components
