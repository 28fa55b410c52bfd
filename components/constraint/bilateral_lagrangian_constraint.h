#pragma once

#include <vector>

#include "framework/base_constraint.h"
#include "framework/data.h"
#include "framework/link.h"

namespace haystack::components {

/// Holds pairs of points together by Lagrange multipliers (SOFA's BilateralLagrangianConstraint,
/// formerly BilateralInteractionConstraint): point first_point[i] of object1 and
/// second_point[i] of object2 share their position, three bilateral rows per pair along the
/// world axes, d = x2 − x1 (m).
class BilateralLagrangianConstraint : public BaseConstraint {
 public:
  BilateralLagrangianConstraint();
  void init() override;
  void bwdInit() override;
  /// State: the last forces (the warm start of the next solve).
  void saveState(StateArchive& out) const override;
  void restoreState(const StateArchive& in) override;
  void buildConstraints(ConstraintSet& set) override;
  void finishStep(Index first_row, const Eigen::Ref<const Eigen::VectorXd>& lambda) override;

  /// The last forces on each pair (N), the force on object2's point (object1 gets the opposite).
  const std::vector<Vec3>& forces() const { return forces_; }

 private:
  Data<std::vector<Index>> first_point_;
  Data<std::vector<Index>> second_point_;
  Link<MechanicalState<Vec3Types>> object1_;
  Link<MechanicalState<Vec3Types>> object2_;
  std::vector<Vec3> forces_;
};

}  // namespace haystack::components
