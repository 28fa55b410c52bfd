#pragma once

#include <vector>

#include <Eigen/Core>

#include "framework/component.h"
#include "framework/constraint_set.h"

namespace haystack {

/// A constraint solved with Lagrange multipliers (SOFA's Lagrangian constraints): at each step it
/// adds rows (Jacobian, free violation, law) at the free-motion positions, and finishes the step
/// from the forces found for them.
class BaseConstraint : public Component {
 public:
  /// Appends this step's rows to `set`, at the current (free-motion) positions. Building again
  /// at the same positions gives the same rows (a build may be repeated, e.g. by a derivative
  /// check): the constraint's state moves on in finishStep() only.
  virtual void buildConstraints(ConstraintSet& set) = 0;
  /// The end of the constraint's step, once the positions are corrected: `lambda` holds the
  /// forces (N) found for the rows this constraint added (its first row being `first_row`). The
  /// constraint keeps what it needs of them (warm starts) and moves its own state on from them
  /// and the corrected positions (SOFA's storeLambda; the needle punctures, cuts and adds or
  /// drops shaft points here).
  virtual void finishStep(Index /*first_row*/,
                          const Eigen::Ref<const Eigen::VectorXd>& /*lambda*/) {}
};

}  // namespace haystack
