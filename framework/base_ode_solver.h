#pragma once

#include "framework/component.h"

namespace haystack {

class BaseLinearSolver;
class MechanicalSystem;

/// Integrates the mechanical states of its node's subtree over one time step.
class BaseOdeSolver : public Component {
 public:
  /// Advances the subtree by dt seconds.
  virtual void solve(double dt) = 0;

  // What constraint corrections need to respond to constraint forces after a step (SOFA's
  // integration factors). An implicit solver with system matrix A: a force Hᵀλ added during the
  // last step changes the velocities by velocityFactor() · A⁻¹ Hᵀλ and the positions by
  // positionFactor() times that.
  /// The DoFs it integrates (nullptr for a solver without an assembled system).
  virtual MechanicalSystem* system() { return nullptr; }
  /// The linear solver holding A of the last step.
  virtual BaseLinearSolver* linearSolver() { return nullptr; }
  /// s: the factor of a force in the last step's right-hand side.
  virtual double velocityFactor() const { return 0; }
  /// s: how a velocity change moves the positions over the last step.
  virtual double positionFactor() const { return 0; }
};

}  // namespace haystack
