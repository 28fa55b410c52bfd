#include "components/linearsolver/warp_preconditioner.h"

#include "framework/node.h"
#include "framework/timing.h"

namespace haystack::components {

WarpPreconditioner::WarpPreconditioner()
    : inner_(this, "linearSolver", "linear solver",
             "the solver that factorises (default: the linear solver after this one in the node)"),
      rotation_finder_(this, "rotationFinder", "rotation finder",
                       "what gives the node rotations, e.g. a corotational "
                       "TetrahedronFEMForceField (default: the first in this node or below)") {}

void WarpPreconditioner::init() {
  if (!inner_) {
    bool after_this = false;
    for (auto* solver : node()->getAll<BaseLinearSolver>()) {
      if (solver == this) {
        after_this = true;
      } else if (after_this) {
        inner_.set(solver);
        break;
      }
    }
    if (!inner_)
      error(
          "no inner solver: put a SparseLDLSolver after this component in the node or link one "
          "(linearSolver=\"@ldl\")");
  }
  if (inner_.get() == this) error("attribute 'linearSolver': cannot be this component itself");
  if (!rotation_finder_) {
    rotation_finder_.set(node()->get<BaseRotationFinder>(Search::kDown));
    if (!rotation_finder_)
      error(
          "no rotation finder: add a TetrahedronFEMForceField to this node or below, or link one "
          "(rotationFinder=\"@fem\")");
  }
  systems_seen_ = 0;
  refactorizations_ = 0;
  offset_ = -1;
  at_factor_.clear();
  since_factor_.clear();
}

void WarpPreconditioner::saveState(StateArchive& out) const {
  out.save(systems_seen_);
  out.save(refactorizations_);
  out.save(offset_);
  out.save(at_factor_);
  out.save(since_factor_);
}

void WarpPreconditioner::restoreState(const StateArchive& in) {
  in.restore(systems_seen_);
  in.restore(refactorizations_);
  in.restore(offset_);
  in.restore(at_factor_);
  in.restore(since_factor_);
}

void WarpPreconditioner::setSystem(const LinearSystem& system) {
  if (!inner_ || !rotation_finder_) return;
  offset_ = system.stateOffset(rotation_finder_->rotatedState());
  {
    ScopedTiming t(node()->timing(), "warp: inner factorisation");
    inner_->setSystem(system);
  }
  rotation_finder_->nodeRotations(at_factor_);
  since_factor_.assign(at_factor_.size(), Mat3::Identity());
  ++refactorizations_;
  ++systems_seen_;
}

void WarpPreconditioner::followSystem(const LinearSystem& system) {
  if (!inner_ || !rotation_finder_) return;
  if (at_factor_.empty()) {
    setSystem(system);  // nothing factorised yet
    return;
  }
  offset_ = system.stateOffset(rotation_finder_->rotatedState());
  ScopedTiming t(node()->timing(), "warp: node rotations");
  rotation_finder_->nodeRotations(current_);
  since_factor_.resize(current_.size());
  for (std::size_t n = 0; n < current_.size() && n < at_factor_.size(); ++n)
    since_factor_[n] = current_[n] * at_factor_[n].transpose();
  ++systems_seen_;
}

void WarpPreconditioner::rotate(const Eigen::VectorXd& x, Eigen::VectorXd& y,
                                bool transpose) const {
  y = x;
  if (offset_ < 0) return;
  const auto nodes = static_cast<long>(since_factor_.size());
  for (long n = 0; n < nodes && offset_ + 3 * n + 2 < x.size(); ++n) {
    const Mat3& q = since_factor_[static_cast<std::size_t>(n)];
    const Vec3 v = x.segment<3>(offset_ + 3 * n);
    y.segment<3>(offset_ + 3 * n) = transpose ? Vec3(q.transpose() * v) : Vec3(q * v);
  }
}

bool WarpPreconditioner::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  if (!inner_) return false;
  rotate(b, rotated_, true);
  if (!inner_->solve(rotated_, inner_solution_)) return false;
  rotate(inner_solution_, x, false);
  return true;
}

bool WarpPreconditioner::solveColumns(const Eigen::MatrixXd& b, Eigen::MatrixXd& x) {
  if (!inner_) return false;
  Eigen::MatrixXd turned(b.rows(), b.cols()), solution;
  Eigen::VectorXd column, rotated;
  for (Eigen::Index c = 0; c < b.cols(); ++c) {
    column = b.col(c);
    rotate(column, rotated, true);
    turned.col(c) = rotated;
  }
  if (!inner_->solveColumns(turned, solution)) return false;
  x.resize(b.rows(), b.cols());
  for (Eigen::Index c = 0; c < b.cols(); ++c) {
    column = solution.col(c);
    rotate(column, rotated, false);
    x.col(c) = rotated;
  }
  return true;
}

bool WarpPreconditioner::addJMInvJt(const Eigen::SparseMatrix<double, Eigen::RowMajor>& j,
                                    double factor, Eigen::MatrixXd& w) {
  if (!inner_) return false;
  if (offset_ < 0) return inner_->addJMInvJt(j, factor, w);
  // (J Q)(r, 3n + k) = Σ_c J(r, 3n + c) Q_n(c, k) on the rotated state's DoFs.
  std::vector<Eigen::Triplet<double>> turned;
  const long end = offset_ + 3 * static_cast<long>(since_factor_.size());
  for (int r = 0; r < j.outerSize(); ++r)
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(j, r); it; ++it) {
      const long col = it.col();
      if (col < offset_ || col >= end) {
        turned.emplace_back(r, it.col(), it.value());
        continue;
      }
      const long n = (col - offset_) / 3;
      const int c = static_cast<int>((col - offset_) % 3);
      const Mat3& q = since_factor_[static_cast<std::size_t>(n)];
      for (int k = 0; k < 3; ++k)
        turned.emplace_back(r, static_cast<int>(offset_ + 3 * n + k), it.value() * q(c, k));
    }
  Eigen::SparseMatrix<double, Eigen::RowMajor> jq(j.rows(), j.cols());
  jq.setFromTriplets(turned.begin(), turned.end());
  return inner_->addJMInvJt(jq, factor, w);
}

std::string WarpPreconditioner::lastSolveSummary() const {
  return "Warp: " + std::to_string(refactorizations_) + " refactorisations in " +
         std::to_string(systems_seen_) + " systems" +
         (inner_ ? "; " + inner_->lastSolveSummary() : "");
}

}  // namespace haystack::components
