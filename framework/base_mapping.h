#pragma once

#include "framework/base_mechanical_state.h"
#include "framework/component.h"

namespace haystack {

/// Maps an input state to an output state (positions forward, forces back), so a surface or a
/// set of points can follow a deformable object. The output state then has no DoFs of its own.
class BaseMapping : public Component {
 public:
  virtual BaseMechanicalState* input() const = 0;
  virtual BaseMechanicalState* output() const = 0;
  /// Output positions and velocities from the input's.
  virtual void apply() = 0;
  /// out.kDx = J·in.kDx
  virtual void applyJ() = 0;
  /// in.kForce += Jᵀ·out.kForce (also used for kDf)
  virtual void applyJT(DerivVec id) = 0;
};

}  // namespace haystack
