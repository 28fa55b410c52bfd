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
  mapped_.clear();
  direct_force_fields_.clear();
  mapped_force_fields_.clear();
  direct_masses_.clear();
  mapped_masses_.clear();
  num_dofs_ = 0;
  collect(node, true);
  orderMappings(std::move(mappings_));
  for (auto* ff : force_fields_)
    (touchesMappedState(ff->states()) ? mapped_force_fields_ : direct_force_fields_).push_back(ff);
  for (auto* mass : masses_)
    (touchesMappedState({mass->state()}) ? mapped_masses_ : direct_masses_).push_back(mass);
  updateFixedMask();
  applyMappings();
}

void MechanicalSystem::orderMappings(std::vector<BaseMapping*> found) {
  mappings_.clear();
  extended_offsets_ = offsets_;
  num_extended_dofs_ = num_dofs_;
  // A mapping is ready when its input has known positions: a DoF state or an earlier output.
  // Those whose input never is (it belongs to another solver's subtree) are left out.
  bool progress = true;
  while (progress) {
    progress = false;
    for (auto& mapping : found) {
      if (!mapping || !mapping->input() || !mapping->output()) continue;
      if (!extended_offsets_.count(mapping->input())) continue;
      BaseMechanicalState* out = mapping->output();
      if (!extended_offsets_.count(out)) {
        extended_offsets_[out] = num_extended_dofs_;
        num_extended_dofs_ += out->numDofs();
        mapped_.push_back(out);
      }
      mappings_.push_back(mapping);
      mapping = nullptr;
      progress = true;
    }
  }
}

bool MechanicalSystem::touchesMappedState(const std::vector<BaseMechanicalState*>& states) const {
  for (auto* s : states)
    if (s && !offsets_.count(s) && extended_offsets_.count(s)) return true;
  return false;
}

void MechanicalSystem::applyMappings() {
  for (auto* mapping : mappings_) mapping->apply();
}

void MechanicalSystem::mappedProjection(Eigen::SparseMatrix<double>& P) const {
  using Sparse = Eigen::SparseMatrix<double>;
  // Rows of P for each state: ∂x_state/∂(DoFs), numDofs(state) x num_dofs_.
  std::unordered_map<const BaseMechanicalState*, Sparse> rows;
  auto rowsOf = [&](BaseMechanicalState* state) -> const Sparse& {
    auto it = rows.find(state);
    if (it != rows.end()) return it->second;
    // A DoF state: a selection of the identity.
    const Index base = offsets_.at(state);
    Sparse selection(state->numDofs(), num_dofs_);
    std::vector<Eigen::Triplet<double>> ones;
    for (Index d = 0; d < state->numDofs(); ++d) ones.emplace_back(d, base + d, 1.0);
    selection.setFromTriplets(ones.begin(), ones.end());
    return rows[state] = std::move(selection);
  };
  Sparse J;
  for (auto* mapping : mappings_) {
    mapping->getJ(J);
    HAYSTACK_ASSERT(
        J.rows() == mapping->output()->numDofs() && J.cols() == mapping->input()->numDofs(),
        "Jacobian of " + mapping->path() + " has the wrong size");
    Sparse product = J * rowsOf(mapping->input());
    rows[mapping->output()] = std::move(product);
  }
  std::vector<Eigen::Triplet<double>> triplets;
  for (Index d = 0; d < num_dofs_; ++d) triplets.emplace_back(d, d, 1.0);
  for (auto* state : mapped_) {
    const Index base = extended_offsets_.at(state);
    const Sparse& r = rows.at(state);
    for (int col = 0; col < r.outerSize(); ++col)
      for (Sparse::InnerIterator it(r, col); it; ++it)
        triplets.emplace_back(base + it.row(), it.col(), it.value());
  }
  P.resize(num_extended_dofs_, num_dofs_);
  P.setFromTriplets(triplets.begin(), triplets.end());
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
  if (id == DerivVec::kVelocity) applyMappings();
}

void MechanicalSystem::computeForce(Eigen::VectorXd& f) {
  // The mapped states may be stale after a reset() or an edit of the DoFs from code.
  applyMappings();
  for (const auto& b : blocks_) b.state->clear(DerivVec::kForce);
  for (auto* s : mapped_) s->clear(DerivVec::kForce);
  for (auto* mass : masses_) mass->addGravityForce(mass->node()->gravity());
  for (auto* ff : force_fields_) ff->addForce();
  // Children before parents, so a chain of mappings brings its forces all the way up.
  for (auto it = mappings_.rbegin(); it != mappings_.rend(); ++it) (*it)->applyJT(DerivVec::kForce);
  gather(DerivVec::kForce, f);
}

void MechanicalSystem::applyMBK(const Eigen::VectorXd& dx, Eigen::VectorXd& out, double m, double b,
                                double k) {
  scatter(DerivVec::kDx, dx);
  for (const auto& block : blocks_) block.state->clear(DerivVec::kDf);
  for (auto* s : mapped_) s->clear(DerivVec::kDf);
  for (auto* mapping : mappings_) mapping->applyJ();
  if (m != 0)
    for (auto* mass : masses_) mass->addMDx(m);
  if (b != 0 || k != 0)
    for (auto* ff : force_fields_) ff->addDForce(k, b);
  for (auto it = mappings_.rbegin(); it != mappings_.rend(); ++it) (*it)->applyJT(DerivVec::kDf);
  gather(DerivVec::kDf, out);
}

void MechanicalSystem::assembleMBK(double m, double b, double k,
                                   Eigen::SparseMatrix<double>& out) const {
  // The structure repeats from step to step: write into the previous pattern, made the first
  // time by a pass that records where the entries go.
  auto contributions = [&] {
    if (m != 0)
      for (auto* mass : direct_masses_) mass->addToMatrix(direct_accumulator_, m);
    if (b != 0 || k != 0)
      for (auto* ff : direct_force_fields_) ff->addToMatrix(direct_accumulator_, k, b);
  };
  if (!direct_accumulator_.hasPattern(num_dofs_)) {
    direct_accumulator_.beginPattern(&offsets_, num_dofs_);
    contributions();
    direct_accumulator_.buildPattern();
  }
  direct_accumulator_.begin(&offsets_, num_dofs_);
  contributions();
  out = direct_accumulator_.finish();
  const bool any_mapped =
      (m != 0 && !mapped_masses_.empty()) || ((b != 0 || k != 0) && !mapped_force_fields_.empty());
  if (!any_mapped) return;
  // Contributions on mapped states, in the numbering of all states, brought to the DoFs as
  // Pᵀ A P (P is the identity on the DoFs and the chained Jacobians on the mapped states).
  TripletAccumulator mapped(extended_offsets_);
  if (m != 0)
    for (auto* mass : mapped_masses_) mass->addToMatrix(mapped, m);
  if (b != 0 || k != 0)
    for (auto* ff : mapped_force_fields_) ff->addToMatrix(mapped, k, b);
  Eigen::SparseMatrix<double> A, P;
  mapped.build(A, num_extended_dofs_);
  mappedProjection(P);
  const Eigen::SparseMatrix<double> AP = A * P;
  out += Eigen::SparseMatrix<double>(P.transpose() * AP);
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
  applyMappings();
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
