#pragma once

#include <vector>

#include "framework/base_mechanical_state.h"
#include "framework/component.h"

namespace haystack {

/// A constraint applied by projection (SOFA's projective constraints): the listed degrees of
/// freedom are held out of the solve (their velocity change is zero).
class BaseProjectiveConstraint : public Component {
 public:
  virtual BaseMechanicalState* state() const = 0;
  /// Appends the constrained degrees of freedom, as indices into the state's flat deriv vector.
  virtual void appendFixedDofs(std::vector<Index>& dofs) const = 0;
};

}  // namespace haystack
