#include "components/constraintcorrection/uncoupled_constraint_correction.h"

#include <algorithm>

#include "framework/node.h"

namespace haystack::components {

UncoupledConstraintCorrection::UncoupledConstraintCorrection()
    : compliance_(this, "compliance", {}, "m/N",
                  "per node: Vec3d one value (or one for all); Rigid3d 7 values (translation, "
                  "then rotation xx xy xz yy yz zz in rad/(N m)), or 7 for all",
                  check::nonNegativeNumbers),
      default_compliance_(this, "defaultCompliance", 1e-5, "m/N",
                          "the compliance of every node when `compliance` is empty",
                          check::nonNegativeNumber),
      state_(this, "mstate", "MechanicalObject", "the constrained state (default: the node's)") {}

void UncoupledConstraintCorrection::init() {
  if (!state_) state_.set(node()->get<BaseMechanicalState>());
  if (!state_) {
    error("no MechanicalObject in this node");
    return;
  }
  const std::size_t per_node = state_->derivDim() == 6 ? 7 : 1;
  const std::size_t n = compliance_->size();
  if (n != 0 && n != per_node && n != per_node * state_->size()) {
    error(compliance_, "expected " + std::to_string(per_node) + " or " +
                           std::to_string(per_node * state_->size()) + " values (" +
                           std::to_string(per_node) + " per node), got " + std::to_string(n));
    return;
  }
  compliance_matrix_ = complianceMatrix();
}

void UncoupledConstraintCorrection::bwdInit() {
  carried_.clear();
  if (!state_) return;
  std::vector<BaseMapping*> mappings = node()->getAll<BaseMapping>(Search::kDown);
  std::vector<const BaseMechanicalState*> moved = {state_.get()};
  for (bool progress = true; progress;) {
    progress = false;
    for (auto*& m : mappings)
      if (m && std::find(moved.begin(), moved.end(), m->input()) != moved.end()) {
        carried_.push_back(m);
        moved.push_back(m->output());
        m = nullptr;
        progress = true;
      }
  }
}

Eigen::MatrixXd UncoupledConstraintCorrection::nodeCompliance(Index n) const {
  const int dim = state_->derivDim();
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(dim, dim);
  const auto& values = *compliance_;
  if (dim == 3) {
    const double value = values.empty()       ? *default_compliance_
                         : values.size() == 1 ? values[0]
                                              : values[n];
    c.diagonal().setConstant(value);
    return c;
  }
  if (values.empty()) {
    c.diagonal().setConstant(*default_compliance_);
    return c;
  }
  const std::size_t base = values.size() == 7 ? 0 : 7 * static_cast<std::size_t>(n);
  c.topLeftCorner<3, 3>().diagonal().setConstant(values[base]);
  const double* r = &values[base + 1];
  c.bottomRightCorner<3, 3>() << r[0], r[1], r[2], r[1], r[3], r[4], r[2], r[4], r[5];
  return c;
}

Eigen::SparseMatrix<double> UncoupledConstraintCorrection::complianceMatrix() const {
  const int dim = state_->derivDim();
  std::vector<Eigen::Triplet<double>> entries;
  for (Index n = 0; n < state_->size(); ++n) {
    const Eigen::MatrixXd c = nodeCompliance(n);
    for (int a = 0; a < dim; ++a)
      for (int b = 0; b < dim; ++b)
        if (c(a, b) != 0) entries.emplace_back(dim * n + a, dim * n + b, c(a, b));
  }
  Eigen::SparseMatrix<double> out(static_cast<int>(state_->numDofs()),
                                  static_cast<int>(state_->numDofs()));
  out.setFromTriplets(entries.begin(), entries.end());
  return out;
}

void UncoupledConstraintCorrection::addCompliance(const ConstraintJacobian& h, Eigen::MatrixXd& w) {
  if (!state_) return;
  const Eigen::SparseMatrix<double> hc = h * compliance_matrix_;
  w += Eigen::MatrixXd(hc * h.transpose());
}

void UncoupledConstraintCorrection::applyCorrection(const ConstraintJacobian& h,
                                                    const Eigen::VectorXd& lambda,
                                                    Eigen::VectorXd& row_motion) {
  if (!state_) return;
  const Eigen::VectorXd dx = compliance_matrix_ * (h.transpose() * lambda);
  const double dt = node()->dt();
  state_->addToPosition(dx, 1.0);
  if (dt > 0) state_->deriv(DerivVec::kVelocity) += dx / dt;
  row_motion += h * dx;
  for (auto* m : carried_) m->apply();
}

}  // namespace haystack::components
