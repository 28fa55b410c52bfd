#include "components/linearsolver/pcg_linear_solver.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "framework/node.h"
#include "framework/timing.h"

namespace haystack::components {

PCGLinearSolver::PCGLinearSolver()
    : iterations_(this, "iterations", 25, "1", "maximum number of iterations",
                  check::positiveInteger),
      tolerance_(this, "tolerance", 1e-5, "1", "stop when |r|/|b| falls to this",
                 check::nonNegativeNumber),
      absolute_tolerance_(this, "absoluteTolerance", 0.0, "N s",
                          "also stop when |r| falls to this (the right-hand side's unit: N s for "
                          "EulerImplicitSolver's h f; a right-hand side made of rounding "
                          "errors, e.g. a body at rest, costs no iteration); 0: off",
                          check::nonNegativeNumber),
      use_preconditioner_(this, "use_precond", true, "", "apply the preconditioner"),
      update_step_(this, "update_step", 1, "1",
                   "refresh the preconditioner every this many systems (time steps)",
                   check::positiveInteger),
      refresh_iterations_(this, "refresh_iterations", 0, "1",
                          "also refresh the preconditioner after a solve that needed more than "
                          "this many iterations (0: only every update_step systems)",
                          check::nonNegativeInteger),
      build_preconditioner_(this, "build_precond", true, "", "SOFA's flag; accepted"),
      warm_start_(this, "warmStart", false, "",
                  "start from the previous solution instead of zero (steps of a slowly "
                  "varying motion need fewer iterations)"),
      preconditioner_(this, "preconditioner", "linear solver",
                      "the preconditioner (default: the other linear solver of this node)") {}

void PCGLinearSolver::init() {
  if (!preconditioner_ && *use_preconditioner_) {
    for (auto* solver : node()->getAll<BaseLinearSolver>())
      if (solver != this) {
        preconditioner_.set(solver);
        break;
      }
    if (!preconditioner_)
      error(
          "no preconditioner: link one (preconditioner=\"@ldl\") or add a SparseLDLSolver to "
          "this node, or set use_precond=\"0\"");
  }
  if (preconditioner_.get() == this)
    error("attribute 'preconditioner': a solver cannot precondition itself");
  previous_.resize(0);
  systems_seen_ = 0;
  since_refresh_ = 0;
  refresh_next_ = false;
  refreshes_ = 0;
  last_iterations_ = 0;
  last_ratio_ = 0;
}

void PCGLinearSolver::saveState(StateArchive& out) const {
  out.save(previous_);
  out.save(systems_seen_);
  out.save(since_refresh_);
  out.save(refresh_next_);
  out.save(refreshes_);
  out.save(last_iterations_);
  out.save(last_ratio_);
}

void PCGLinearSolver::restoreState(const StateArchive& in) {
  in.restore(previous_);
  in.restore(systems_seen_);
  in.restore(since_refresh_);
  in.restore(refresh_next_);
  in.restore(refreshes_);
  in.restore(last_iterations_);
  in.restore(last_ratio_);
}

void PCGLinearSolver::setSystem(const LinearSystem& system) {
  system_ = &system;
  if (*use_preconditioner_ && preconditioner_) {
    if (systems_seen_ == 0 || since_refresh_ >= *update_step_ || refresh_next_) {
      ScopedTiming t(node()->timing(), "pcg: preconditioner refresh");
      preconditioner_->setSystem(system);
      ++refreshes_;
      since_refresh_ = 0;
      refresh_next_ = false;
    } else {
      ScopedTiming t(node()->timing(), "pcg: preconditioner follows");
      preconditioner_->followSystem(system);
    }
  }
  ++since_refresh_;
  ++systems_seen_;
}

bool PCGLinearSolver::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  const bool warm = *warm_start_ && previous_.size() == b.size();
  Eigen::MatrixXd solution = warm ? Eigen::MatrixXd(previous_) : Eigen::MatrixXd();
  if (!iterate(b, solution, warm)) return false;
  x = solution.col(0);
  if (*warm_start_) previous_ = x;
  return true;
}

bool PCGLinearSolver::solveColumns(const Eigen::MatrixXd& b, Eigen::MatrixXd& x) {
  return iterate(b, x, /*warm=*/false);
}

bool PCGLinearSolver::iterate(const Eigen::MatrixXd& b, Eigen::MatrixXd& x, bool warm) {
  const Eigen::Index n = b.rows();
  const bool precondition = *use_preconditioner_ && preconditioner_;
  if (!warm) x.setZero(n, b.cols());
  Eigen::MatrixXd r = b, z(n, b.cols()), p(n, b.cols());
  std::vector<Eigen::Index> active;  // the columns still iterating
  std::vector<double> norm_b(static_cast<std::size_t>(b.cols())), rz(norm_b.size()),
      ratios(norm_b.size(), 0.0);
  last_iterations_ = 0;
  last_ratio_ = 0;
  Eigen::VectorXd direction;
  for (Eigen::Index c = 0; c < b.cols(); ++c) {
    const auto k = static_cast<std::size_t>(c);
    norm_b[k] = b.col(c).norm();
    // Nothing to solve (a right-hand side of rounding errors, say): no iteration.
    if (norm_b[k] == 0 || (!warm && norm_b[k] <= *absolute_tolerance_)) {
      x.col(c).setZero();
      continue;
    }
    if (warm) {
      direction = x.col(c);
      system_->multiply(direction, q_);
      r.col(c) = b.col(c) - q_;
      ratios[k] = r.col(c).norm() / norm_b[k];
      if (ratios[k] <= *tolerance_ || r.col(c).norm() <= *absolute_tolerance_) continue;
    }
    active.push_back(c);
  }
  // z = M⁻¹ r on the active columns, in one preconditioner solve.
  Eigen::MatrixXd in, out;
  auto apply_preconditioner = [&] {
    if (!precondition) {
      for (const Eigen::Index c : active) z.col(c) = r.col(c);
      return true;
    }
    ScopedTiming t(node()->timing(), "pcg: preconditioner solves");
    in.resize(n, static_cast<Eigen::Index>(active.size()));
    for (std::size_t k = 0; k < active.size(); ++k)
      in.col(static_cast<Eigen::Index>(k)) = r.col(active[k]);
    if (!preconditioner_->solveColumns(in, out)) return false;
    for (std::size_t k = 0; k < active.size(); ++k)
      z.col(active[k]) = out.col(static_cast<Eigen::Index>(k));
    return true;
  };
  if (!active.empty() && !apply_preconditioner()) return false;
  for (const Eigen::Index c : active) {
    p.col(c) = z.col(c);
    rz[static_cast<std::size_t>(c)] = r.col(c).dot(z.col(c));
  }
  for (int it = 1; it <= *iterations_ && !active.empty(); ++it) {
    std::vector<Eigen::Index> still;
    for (const Eigen::Index c : active) {
      const auto k = static_cast<std::size_t>(c);
      direction = p.col(c);
      {
        ScopedTiming t(node()->timing(), "pcg: operator products");
        system_->multiply(direction, q_);
      }
      const double den = direction.dot(q_);
      if (den == 0) continue;
      const double alpha = rz[k] / den;
      x.col(c) += alpha * direction;
      r.col(c) -= alpha * q_;
      const double ratio = ratios[k] = r.col(c).norm() / norm_b[k];
      last_iterations_ = std::max(last_iterations_, it);
      if (ratio <= *tolerance_ || ratio * norm_b[k] <= *absolute_tolerance_) continue;
      still.push_back(c);
    }
    active = std::move(still);
    if (active.empty()) break;
    if (!apply_preconditioner()) return false;
    for (const Eigen::Index c : active) {
      const auto k = static_cast<std::size_t>(c);
      const double rz_next = r.col(c).dot(z.col(c));
      p.col(c) = z.col(c) + (rz_next / rz[k]) * p.col(c);
      rz[k] = rz_next;
    }
  }
  if (!ratios.empty()) last_ratio_ = *std::max_element(ratios.begin(), ratios.end());
  if (*refresh_iterations_ > 0 && last_iterations_ > *refresh_iterations_) refresh_next_ = true;
  return true;
}

BaseLinearSolver* PCGLinearSolver::complianceSolver() {
  if (*use_preconditioner_ && preconditioner_) return preconditioner_->complianceSolver();
  return this;
}

std::string PCGLinearSolver::lastSolveSummary() const {
  return "PCG: " + std::to_string(last_iterations_) +
         " iterations, |r|/|b| = " + std::to_string(last_ratio_) + ", " +
         std::to_string(refreshes_) + " preconditioner refreshes";
}

}  // namespace haystack::components
