#include "components/linearsolver/cg_linear_solver.h"

#include <cmath>

namespace haystack::components {

CGLinearSolver::CGLinearSolver()
    : iterations_(this, "iterations", 25, "1", "maximum number of iterations",
                  check::positiveInteger),
      tolerance_(this, "tolerance", 1e-5, "1", "stop when |r|/|b| falls to this",
                 check::nonNegativeNumber),
      threshold_(this, "threshold", 1e-5, "", "stop when |pᵀAp| falls to this",
                 check::nonNegativeNumber),
      warm_start_(this, "warmStart", false, "", "start from the previous solution") {
  addFieldAlias(&iterations_, "maxIter");
  addFieldAlias(&threshold_, "smallDenominatorThreshold");
}

void CGLinearSolver::init() {
  solve_count_ = 0;
  last_x_.resize(0);
  last_iterations_ = 0;
  last_ratio_ = 0;
  last_stop_ = "";
}

void CGLinearSolver::saveState(StateArchive& out) const {
  out.save(last_x_);
  out.save(solve_count_);
  out.save(last_iterations_);
  out.save(last_ratio_);
  out.save(last_stop_);
}

void CGLinearSolver::restoreState(const StateArchive& in) {
  in.restore(last_x_);
  in.restore(solve_count_);
  in.restore(last_iterations_);
  in.restore(last_ratio_);
  in.restore(last_stop_);
}

bool CGLinearSolver::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  const Index n = system_->size();
  if (*warm_start_ && last_x_.size() == static_cast<Eigen::Index>(n)) {
    x = last_x_;
    system_->multiply(x, q_);
    r_ = b - q_;
  } else {
    x.setZero(n);
    r_ = b;
  }
  const double norm_b = b.norm();
  double rho = 0, rho_previous = 0;
  int iteration = 0;
  last_stop_ = "iterations";
  last_ratio_ = norm_b > 0 ? r_.norm() / norm_b : 0.0;
  if (norm_b != 0.0) {
    for (iteration = 1; iteration <= *iterations_; ++iteration) {
      rho = r_.squaredNorm();
      last_ratio_ = std::sqrt(rho) / norm_b;
      const bool first_ever = iteration == 1 && solve_count_ == 0;
      if (last_ratio_ <= *tolerance_ && !first_ever) {
        last_stop_ = "tolerance";
        break;
      }
      if (iteration == 1) {
        p_ = r_;
      } else {
        p_ = r_ + (rho / rho_previous) * p_;
      }
      system_->multiply(p_, q_);
      const double den = p_.dot(q_);
      if (den == 0.0) {
        last_stop_ = "zero denominator";
        break;
      }
      if (std::abs(den) <= *threshold_ && !first_ever) {
        last_stop_ = "threshold";
        break;
      }
      const double alpha = rho / den;
      x += alpha * p_;
      r_ -= alpha * q_;
      rho_previous = rho;
    }
  } else {
    last_stop_ = "zero right-hand side";
  }
  last_iterations_ = std::min(iteration, *iterations_);
  ++solve_count_;
  if (*warm_start_) last_x_ = x;
  return true;
}

std::string CGLinearSolver::lastSolveSummary() const {
  return "CG: " + std::to_string(last_iterations_) +
         " iterations, |r|/|b| = " + std::to_string(last_ratio_) + ", stopped by " + last_stop_;
}

}  // namespace haystack::components
