#pragma once

#include <vector>

#include "framework/base_force_field.h"
#include "framework/data.h"
#include "framework/link.h"

namespace haystack::components {

/// Springs that pull nodes back to their rest positions (SOFA's RestShapeSpringsForceField, on
/// Vec3d): f_i = −k_i (x_i − x0_i), energy ½ k_i |x_i − x0_i|², K = −k_i I per node, no damping.
/// `points`: the nodes (empty: all); `stiffness`: k in N/m, one value for all of them or one per
/// point. A compliant anchor: where a FixedConstraint holds nodes rigidly, and strain gathers in
/// the elements at the edge of the fixed region, these hold them elastically (a ligament, an
/// attachment to surrounding tissue).
class RestShapeSpringsForceField : public BaseForceField {
 public:
  RestShapeSpringsForceField();
  void init() override;
  void addForce() override;
  void addDForce(double kFactor, double bFactor) override;
  void addToMatrix(MatrixAccumulator& matrix, double kFactor, double bFactor) override;
  double potentialEnergy() const override;
  std::vector<BaseMechanicalState*> states() const override { return {mstate_.get()}; }

 private:
  Data<std::vector<Index>> points_;
  Data<std::vector<double>> stiffness_;
  Link<MechanicalState<Vec3Types>> mstate_;
  std::vector<Index> nodes_;
  std::vector<double> k_;  // N/m, per node of nodes_
};

}  // namespace haystack::components
