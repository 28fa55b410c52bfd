#include "components/projectiveconstraint/fixed_constraint.h"

#include "framework/state_access.h"

namespace haystack::components {

template <class DataTypes>
FixedConstraint<DataTypes>::FixedConstraint()
    : indices_(this, "indices", {0}, "",
               "indices of the fixed nodes (default: node 0, as SOFA's FixedProjectiveConstraint)"),
      fix_all_(this, "fixAll", false, "", "fix every node of the state"),
      mstate_(this, "mstate", "MechanicalObject", "the state (default: the node's)") {}

template <class DataTypes>
void FixedConstraint<DataTypes>::init() {
  auto* state = findState<DataTypes>(*this, mstate_);
  if (!state) return;
  if (!*fix_all_) indicesInRange(*this, indices_, *indices_, *state);
}

template <class DataTypes>
void FixedConstraint<DataTypes>::appendFixedDofs(std::vector<Index>& dofs) const {
  constexpr Index D = DataTypes::kDerivDim;
  if (*fix_all_) {
    for (Index i = 0; i < mstate_->numDofs(); ++i) dofs.push_back(i);
    return;
  }
  for (Index node : *indices_)
    for (Index k = 0; k < D; ++k) dofs.push_back(node * D + k);
}

template class FixedConstraint<Vec3Types>;
template class FixedConstraint<Rigid3Types>;

}  // namespace haystack::components
