#pragma once

#include <vector>

#include "framework/base_mechanical_state.h"
#include "framework/component.h"
#include "framework/matrix_accumulator.h"

namespace haystack {

/// An internal or interaction force f(x, v) on one or more mechanical states.
/// K = ∂f/∂x and B = ∂f/∂v (K is negative semi-definite for an elastic force).
class BaseForceField : public Component {
 public:
  /// Adds f(x, v) into each state's force vector.
  virtual void addForce() = 0;
  /// df += kFactor·K·dx + bFactor·B·dx, reading each state's kDx and adding into its kDf.
  virtual void addDForce(double kFactor, double bFactor) = 0;
  /// Adds kFactor·K + bFactor·B to the global matrix.
  virtual void addToMatrix(MatrixAccumulator& matrix, double kFactor, double bFactor) = 0;
  /// Potential energy in J, where defined (0 otherwise).
  virtual double potentialEnergy() const { return 0.0; }
  /// The states this force acts on.
  virtual std::vector<BaseMechanicalState*> states() const = 0;
};

}  // namespace haystack
