#pragma once

#include <vector>

#include "framework/base_mass.h"
#include "framework/data.h"
#include "framework/link.h"

namespace haystack::components {

/// The same mass at every node (SOFA's UniformMass). Either `totalMass` (spread evenly) or
/// `vertexMass` (per node) may be given, not both.
/// For Rigid3d, `vertexMass` may also be SOFA's "mass volume I11 I12 I13 I21 ... I33", where the
/// 3x3 matrix is the inertia per unit mass in the body frame (m²); it defaults to the identity.
template <class DataTypes>
class UniformMass : public BaseMass {
 public:
  UniformMass();
  void init() override;

  BaseMechanicalState* state() const override { return mstate_.get(); }
  void addMDx(double factor) override;
  void addToMatrix(MatrixAccumulator& matrix, double factor) override;
  void addGravityForce(const Vec3& gravity) override;
  double kineticEnergy() const override;
  double totalMass() const override;
  /// Mass of one node, kg.
  double nodeMass() const { return node_mass_; }

 private:
  Data<std::vector<double>> vertex_mass_;
  Data<double> total_mass_;
  Link<MechanicalState<DataTypes>> mstate_;
  double node_mass_ = 0.0;                // kg
  Mat3 unit_inertia_ = Mat3::Identity();  // body frame, per unit mass, m²
};

}  // namespace haystack::components
