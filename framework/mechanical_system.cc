#include "framework/mechanical_system.h"

#include "framework/base_ode_solver.h"
#include "framework/error.h"
#include "framework/node.h"

namespace haystack {

void MechanicalSystem::build(Node& node) {
  blocks_.clear();
  offsets_.clear();
  force_fields_.clear();
  masses_.clear();
  projective_.clear();
  mappings_.clear();
  num_dofs_ = 0;
  collect(node, true);
  updateFixedMask();
}

void MechanicalSystem::collect(Node& node, bool is_top) {
  if (!is_top && node.get<BaseOdeSolver>()) return;  // that subtree is integrated by its own solver
  if (!node.isActive()) return;
  for (auto* mapping : node.getAll<BaseMapping>()) mappings_.push_back(mapping);
  for (auto* state : node.getAll<BaseMechanicalState>()) {
    bool mapped = false;
    for (auto* mapping : mappings_) mapped |= (mapping->output() == state);
    if (mapped) continue;  // its motion comes from the mapping's input
    offsets_[state] = num_dofs_;
    blocks_.push_back({state, num_dofs_});
    num_dofs_ += state->numDofs();
  }
  for (auto* ff : node.getAll<BaseForceField>()) force_fields_.push_back(ff);
  for (auto* mass : node.getAll<BaseMass>()) masses_.push_back(mass);
  for (auto* pc : node.getAll<BaseProjectiveConstraint>()) projective_.push_back(pc);
  for (const auto& child : node.children()) collect(*child, false);
}

long MechanicalSystem::offset(const BaseMechanicalState* state) const {
  auto it = offsets_.find(state);
  return it == offsets_.end() ? -1 : static_cast<long>(it->second);
}

void MechanicalSystem::updateFixedMask() {
  fixed_.assign(num_dofs_, 0);
  std::vector<Index> dofs;
  for (auto* pc : projective_) {
    const long base = offset(pc->state());
    if (base < 0) continue;
    dofs.clear();
    pc->appendFixedDofs(dofs);
    for (Index d : dofs) {
      HAYSTACK_ASSERT(d < pc->state()->numDofs(), "fixed DoF out of range in " + pc->path());
      fixed_[base + d] = 1;
    }
  }
}

void MechanicalSystem::gather(DerivVec id, Eigen::VectorXd& out) const {
  out.resize(num_dofs_);
  for (const auto& b : blocks_) out.segment(b.offset, b.state->numDofs()) = b.state->deriv(id);
}

void MechanicalSystem::scatter(DerivVec id, const Eigen::VectorXd& in) {
  HAYSTACK_ASSERT(in.size() == num_dofs_, "vector size does not match the system");
  for (const auto& b : blocks_) b.state->deriv(id) = in.segment(b.offset, b.state->numDofs());
}

void MechanicalSystem::computeForce(Eigen::VectorXd& f) {
  for (const auto& b : blocks_) b.state->clear(DerivVec::kForce);
  for (auto* mass : masses_) mass->addGravityForce(mass->node()->gravity());
  for (auto* ff : force_fields_) ff->addForce();
  gather(DerivVec::kForce, f);
}

void MechanicalSystem::applyMBK(const Eigen::VectorXd& dx, Eigen::VectorXd& out, double m, double b,
                                double k) {
  scatter(DerivVec::kDx, dx);
  for (const auto& block : blocks_) block.state->clear(DerivVec::kDf);
  if (m != 0)
    for (auto* mass : masses_) mass->addMDx(m);
  if (b != 0 || k != 0)
    for (auto* ff : force_fields_) ff->addDForce(k, b);
  gather(DerivVec::kDf, out);
}

void MechanicalSystem::assembleMBK(double m, double b, double k,
                                   Eigen::SparseMatrix<double>& out) const {
  TripletAccumulator accumulator(offsets_);
  if (m != 0)
    for (auto* mass : masses_) mass->addToMatrix(accumulator, m);
  if (b != 0 || k != 0)
    for (auto* ff : force_fields_) ff->addToMatrix(accumulator, k, b);
  accumulator.build(out, num_dofs_);
}

void MechanicalSystem::project(Eigen::VectorXd& v) const {
  for (Index i = 0; i < num_dofs_; ++i)
    if (fixed_[i]) v[i] = 0.0;
}

void MechanicalSystem::projectMatrix(Eigen::SparseMatrix<double>& matrix) const {
  bool any = false;
  for (char c : fixed_) any |= (c != 0);
  if (!any) return;
  for (int col = 0; col < matrix.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(matrix, col); it; ++it)
      if (fixed_[it.row()] || fixed_[it.col()]) it.valueRef() = (it.row() == it.col()) ? 1.0 : 0.0;
  // Fixed DoFs without a diagonal entry yet (no mass, no stiffness) still need their 1.
  std::vector<Eigen::Triplet<double>> missing;
  for (Index i = 0; i < num_dofs_; ++i)
    if (fixed_[i] && matrix.coeff(i, i) == 0.0) missing.emplace_back(i, i, 1.0);
  if (!missing.empty()) {
    Eigen::SparseMatrix<double> diagonal(matrix.rows(), matrix.cols());
    diagonal.setFromTriplets(missing.begin(), missing.end());
    matrix += diagonal;
  }
}

void MechanicalSystem::addToPositions(const Eigen::VectorXd& dx, double factor) {
  for (const auto& b : blocks_)
    b.state->addToPosition(dx.segment(b.offset, b.state->numDofs()), factor);
}

double MechanicalSystem::kineticEnergy() const {
  double e = 0;
  for (auto* mass : masses_) e += mass->kineticEnergy();
  return e;
}

double MechanicalSystem::potentialEnergy() const {
  double e = 0;
  for (auto* ff : force_fields_) e += ff->potentialEnergy();
  return e;
}

void ProjectedMBKSystem::multiply(const Eigen::VectorXd& x, Eigen::VectorXd& y) const {
  Eigen::VectorXd px = x;
  system_.project(px);
  system_.applyMBK(px, y, m_, b_, k_);
  system_.project(y);
  const auto& fixed = system_.fixedMask();
  for (Index i = 0; i < system_.numDofs(); ++i)
    if (fixed[i]) y[i] = x[i];
}

void ProjectedMBKSystem::assemble(Eigen::SparseMatrix<double>& out) const {
  system_.assembleMBK(m_, b_, k_, out);
  system_.projectMatrix(out);
}

}  // namespace haystack
