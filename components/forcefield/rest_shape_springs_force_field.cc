#include "components/forcefield/rest_shape_springs_force_field.h"

#include <string>

#include "framework/state_access.h"

namespace haystack::components {

RestShapeSpringsForceField::RestShapeSpringsForceField()
    : points_(this, "points", {}, "", "nodes pulled back to their rest positions (empty: all)"),
      stiffness_(this, "stiffness", {100.0}, "N/m",
                 "spring stiffness: one value for every point, or one per point (SOFA's default "
                 "100)",
                 check::nonNegativeNumbers),
      mstate_(this, "mstate", "MechanicalObject", "the state (default: the node's)") {}

void RestShapeSpringsForceField::init() {
  nodes_.clear();
  k_.clear();
  auto* state = findState<Vec3Types>(*this, mstate_);
  if (!state) return;
  std::vector<Index> nodes = *points_;
  if (nodes.empty())
    for (Index i = 0; i < state->size(); ++i) nodes.push_back(i);
  if (!indicesInRange(*this, points_, nodes, *state)) return;
  const std::vector<double>& k = *stiffness_;
  if (k.size() != 1 && k.size() != nodes.size()) {
    error(stiffness_, "expected 1 stiffness or " + std::to_string(nodes.size()) +
                          " (one per point), got " + std::to_string(k.size()));
    return;
  }
  nodes_ = std::move(nodes);
  k_ = k.size() == 1 ? std::vector<double>(nodes_.size(), k[0]) : k;
}

void RestShapeSpringsForceField::addForce() {
  auto& f = mstate_->f();
  const auto& x = mstate_->x();
  const auto& x0 = mstate_->x0();
  for (std::size_t j = 0; j < nodes_.size(); ++j) {
    const Index i = nodes_[j];
    f[i] -= k_[j] * (x[i] - x0[i]);
  }
}

void RestShapeSpringsForceField::addDForce(double kFactor, double /*bFactor*/) {
  const auto& dx = mstate_->vec(DerivVec::kDx);
  auto& df = mstate_->vec(DerivVec::kDf);
  for (std::size_t j = 0; j < nodes_.size(); ++j) df[nodes_[j]] -= kFactor * k_[j] * dx[nodes_[j]];
}

void RestShapeSpringsForceField::addToMatrix(MatrixAccumulator& matrix, double kFactor,
                                             double /*bFactor*/) {
  const long offset = matrix.offset(mstate_.get());
  if (offset < 0) return;
  for (std::size_t j = 0; j < nodes_.size(); ++j) {
    const Index r = static_cast<Index>(offset) + 3 * nodes_[j];
    matrix.add(r, r, Mat3(-kFactor * k_[j] * Mat3::Identity()));
  }
}

double RestShapeSpringsForceField::potentialEnergy() const {
  double e = 0;
  const auto& x = mstate_->x();
  const auto& x0 = mstate_->x0();
  for (std::size_t j = 0; j < nodes_.size(); ++j)
    e += 0.5 * k_[j] * (x[nodes_[j]] - x0[nodes_[j]]).squaredNorm();
  return e;
}

}  // namespace haystack::components
