#pragma once

#include "framework/base_mechanical_state.h"
#include "framework/component.h"
#include "framework/matrix_accumulator.h"

namespace haystack {

/// The mass matrix M of one mechanical state.
class BaseMass : public Component {
 public:
  virtual BaseMechanicalState* state() const = 0;
  /// df += factor·M·dx, on the state's kDx and kDf.
  virtual void addMDx(double factor) = 0;
  /// Adds factor·M to the global matrix.
  virtual void addToMatrix(MatrixAccumulator& matrix, double factor) = 0;
  /// f += M·g, g in m/s² (world frame).
  virtual void addGravityForce(const Vec3& gravity) = 0;
  /// ½ vᵀ M v in J.
  virtual double kineticEnergy() const = 0;
  /// Total mass in kg.
  virtual double totalMass() const = 0;
};

}  // namespace haystack
