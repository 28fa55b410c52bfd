#pragma once

#include <vector>

#include <Eigen/Core>

#include "framework/component.h"
#include "framework/constraint_set.h"

namespace haystack {

/// A constraint solved with Lagrange multipliers (SOFA's Lagrangian constraints): at each step it
/// adds rows (Jacobian, free violation, law) at the free-motion positions, and is told the forces
/// found for them.
class BaseConstraint : public Component {
 public:
  /// Appends this step's rows to `set`, at the current (free-motion) positions.
  virtual void buildConstraints(ConstraintSet& set) = 0;
  /// The forces (N) found for the rows this constraint added, its first row being `first_row`.
  virtual void storeLambda(Index /*first_row*/,
                           const Eigen::Ref<const Eigen::VectorXd>& /*lambda*/) {}
};

}  // namespace haystack
