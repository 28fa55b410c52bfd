#pragma once

#include <vector>

#include "framework/base_force_field.h"
#include "framework/data.h"
#include "framework/link.h"

namespace haystack::components {

/// A constant force on some nodes (SOFA's ConstantForceField): `forces` gives one force per
/// index, `force` the same force on each, `totalForce` a force shared equally among them.
/// With no `indices`, every node. Forces in N (Rigid3d: force then torque, N and N·m), world frame.
template <class DataTypes>
class ConstantForceField : public BaseForceField {
 public:
  using Deriv = typename DataTypes::Deriv;
  ConstantForceField();
  void init() override;
  void addForce() override;
  void addDForce(double, double) override {}
  void addToMatrix(MatrixAccumulator&, double, double) override {}
  double potentialEnergy() const override;
  std::vector<BaseMechanicalState*> states() const override { return {mstate_.get()}; }

 private:
  Data<std::vector<Index>> indices_;
  Data<std::vector<Deriv>> forces_;
  Data<Deriv> force_;
  Data<Deriv> total_force_;
  Link<MechanicalState<DataTypes>> mstate_;
  std::vector<Index> applied_indices_;
  std::vector<Deriv> applied_forces_;
};

}  // namespace haystack::components
