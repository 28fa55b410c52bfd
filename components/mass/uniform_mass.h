#pragma once

#include <vector>

#include "framework/base_mass.h"
#include "framework/data.h"
#include "framework/link.h"

namespace haystack::components {

/// The same mass at every node (SOFA's UniformMass). Either `totalMass` (spread evenly) or
/// `vertexMass` (per node) may be given, not both.
/// For Rigid3d, `vertexMass` may also be SOFA's "mass volume I11 I12 I13 I21 ... I33", where the
/// 3x3 matrix is the inertia per unit mass in the body frame (m²); it defaults to the identity
/// (SOFA's default, far too large for small bodies such as the frames of a needle). For Rigid3d,
/// `totalMass` may come with such a `vertexMass`, as SOFA allows: totalMass / n is each frame's
/// mass and vertexMass gives the inertia per unit mass (its own mass entry is not used). For the
/// frames of a beam of n segments of length l and radius r, a sensible inertia per unit mass is
/// diag(r²/2, l²/12 + r²/4, l²/12 + r²/4) (a segment about its centre, x along the beam).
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
