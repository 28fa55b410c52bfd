#pragma once

#include <vector>

#include "framework/base_projective_constraint.h"
#include "framework/data.h"
#include "framework/link.h"

namespace haystack::components {

/// Holds nodes in place (SOFA's FixedProjectiveConstraint, formerly FixedConstraint): all their
/// degrees of freedom are left out of the solve, so they keep their initial position.
template <class DataTypes>
class FixedConstraint : public BaseProjectiveConstraint {
 public:
  FixedConstraint();
  void init() override;
  BaseMechanicalState* state() const override { return mstate_.get(); }
  void appendFixedDofs(std::vector<Index>& dofs) const override;
  const std::vector<Index>& indices() const { return *indices_; }

 private:
  Data<std::vector<Index>> indices_;
  Data<bool> fix_all_;
  Link<MechanicalState<DataTypes>> mstate_;
};

}  // namespace haystack::components
