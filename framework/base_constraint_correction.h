#pragma once

#include <Eigen/Core>

#include "framework/base_mechanical_state.h"
#include "framework/component.h"
#include "framework/constraint_set.h"

namespace haystack {

/// How one object responds to constraint forces (SOFA's constraint corrections): its compliance
/// seen from the constraint rows, and the corrective motion for given forces.
class BaseConstraintCorrection : public Component {
 public:
  virtual BaseMechanicalState* state() const = 0;
  /// W += H C Hᵀ (m/N): C the object's compliance over the step (positions per force).
  virtual void addCompliance(const ConstraintJacobian& h, Eigen::MatrixXd& w) = 0;
  /// Moves the object by its response to the forces Hᵀ λ: x += C Hᵀ λ, v accordingly, and adds
  /// the motion along the rows, H Δx (m), to `row_motion` (it equals W λ when the compliance
  /// is exact; an approximate one, e.g. from a preconditioner, makes them differ).
  virtual void applyCorrection(const ConstraintJacobian& h, const Eigen::VectorXd& lambda,
                               Eigen::VectorXd& row_motion) = 0;
  /// Called before a refinement pass (the rows did not move by W λ): a correction whose
  /// compliance in addCompliance() was approximate and that now knows a better one (it solved
  /// for its rows in applyCorrection()) replaces its part of W, so that the next corrections move
  /// the rows by exactly W Δλ, and returns true. The default keeps W.
  virtual bool improveCompliance(const ConstraintJacobian& /*h*/, Eigen::MatrixXd& /*w*/) {
    return false;
  }
};

}  // namespace haystack
