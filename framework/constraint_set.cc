#include "framework/constraint_set.h"

#include <algorithm>

namespace haystack {

Index ConstraintSet::addBlock(std::unique_ptr<ConstraintResolution> law) {
  const Index first = numRows();
  const int n = law->size();
  violations_.conservativeResize(first + n);
  initial_.conservativeResize(first + n);
  violations_.segment(first, n).setZero();
  initial_.segment(first, n).setZero();
  block_rows_.push_back(first);
  blocks_.push_back(std::move(law));
  return first;
}

void ConstraintSet::add(Index row, BaseMechanicalState* state, Index dof, double value) {
  auto found = entries_.find(state);
  if (found == entries_.end()) {
    states_.push_back(state);
    found = entries_.emplace(state, std::vector<Eigen::Triplet<double>>{}).first;
  }
  found->second.emplace_back(static_cast<int>(row), static_cast<int>(dof), value);
}

void ConstraintSet::addVec3(Index row, BaseMechanicalState* state, Index node,
                            const Vec3& direction, int first) {
  const Index base = node * static_cast<Index>(state->derivDim()) + static_cast<Index>(first);
  for (int c = 0; c < 3; ++c)
    if (direction[c] != 0) add(row, state, base + static_cast<Index>(c), direction[c]);
}

ConstraintJacobian ConstraintSet::jacobian(const BaseMechanicalState* state) const {
  ConstraintJacobian h(static_cast<int>(numRows()), static_cast<int>(state->numDofs()));
  const auto found = entries_.find(state);
  if (found != entries_.end()) h.setFromTriplets(found->second.begin(), found->second.end());
  return h;
}

void ConstraintSet::clear() {
  blocks_.clear();
  block_rows_.clear();
  violations_.resize(0);
  initial_.resize(0);
  states_.clear();
  entries_.clear();
}

}  // namespace haystack
