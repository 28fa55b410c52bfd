#include "components/forcefield/constant_force_field.h"

#include "framework/state_access.h"

namespace haystack::components {

template <class DataTypes>
ConstantForceField<DataTypes>::ConstantForceField()
    : indices_(this, "indices", {}, "", "nodes the force applies to (empty: all)"),
      forces_(this, "forces", {}, "N", "one force per index"),
      force_(this, "force", Deriv::Zero(), "N", "the same force on every index"),
      total_force_(this, "totalForce", Deriv::Zero(), "N", "a force shared equally by the indices"),
      mstate_(this, "mstate", "MechanicalObject", "the state (default: the node's)") {}

template <class DataTypes>
void ConstantForceField<DataTypes>::init() {
  auto* state = findState<DataTypes>(*this, mstate_);
  if (!state) return;
  const int given = forces_.isSet() + force_.isSet() + total_force_.isSet();
  if (given > 1) {
    error("give only one of forces, force and totalForce");
    return;
  }
  applied_indices_ = *indices_;
  if (applied_indices_.empty())
    for (Index i = 0; i < state->size(); ++i) applied_indices_.push_back(i);
  if (!indicesInRange(*this, indices_, applied_indices_, *state)) return;
  const std::size_t n = applied_indices_.size();
  if (forces_.isSet()) {
    if (forces_->size() != n) {
      error(forces_, "expected " + std::to_string(n) + " forces (one per index), got " +
                         std::to_string(forces_->size()));
      return;
    }
    applied_forces_ = *forces_;
  } else if (total_force_.isSet()) {
    applied_forces_.assign(n, n ? Deriv(*total_force_ / static_cast<double>(n)) : Deriv::Zero());
  } else {
    applied_forces_.assign(n, *force_);
  }
}

template <class DataTypes>
void ConstantForceField<DataTypes>::addForce() {
  auto& f = mstate_->f();
  for (std::size_t k = 0; k < applied_indices_.size(); ++k)
    f[applied_indices_[k]] += applied_forces_[k];
}

template <class DataTypes>
double ConstantForceField<DataTypes>::potentialEnergy() const {
  double e = 0;
  const auto& x = mstate_->x();
  for (std::size_t k = 0; k < applied_indices_.size(); ++k)
    e -= applied_forces_[k].template head<3>().dot(DataTypes::point(x[applied_indices_[k]]));
  return e;
}

template class ConstantForceField<Vec3Types>;
template class ConstantForceField<Rigid3Types>;

}  // namespace haystack::components
