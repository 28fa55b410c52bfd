#pragma once

#include <Eigen/Sparse>

#include "framework/base_mechanical_state.h"
#include "framework/component.h"

namespace haystack {

/// Maps an input state to an output state (positions forward, forces back), so a surface or a
/// set of points can follow a deformable object. The output state then has no DoFs of its own:
/// the MechanicalSystem propagates positions and velocities down, and forces up, through J.
class BaseMapping : public Component {
 public:
  virtual BaseMechanicalState* input() const = 0;
  virtual BaseMechanicalState* output() const = 0;
  /// Output positions and velocities from the input's.
  virtual void apply() = 0;
  /// out.kDx = J·in.kDx
  virtual void applyJ() = 0;
  /// in.id += Jᵀ·out.id, for id kForce or kDf.
  virtual void applyJT(DerivVec id) = 0;
  /// The Jacobian J = ∂x_out/∂x_in at the current state: rows are the output's flat DoFs
  /// (output()->numDofs()), columns the input's (input()->numDofs()).
  virtual void getJ(Eigen::SparseMatrix<double>& J) const = 0;
};

}  // namespace haystack
