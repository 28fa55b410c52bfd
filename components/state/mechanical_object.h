#pragma once

#include <array>
#include <string>
#include <vector>

#include "framework/base_mechanical_state.h"
#include "framework/data.h"

namespace haystack::components {

/// The degrees of freedom of an object (SOFA's MechanicalObject): Vec3d points or Rigid3d frames.
///
/// Parameters, as SOFA reads them: the initial `position` (n), `velocity` (n or empty),
/// `rest_position` (n, or empty: the initial positions times `restScale`, after the transform),
/// and a transform applied once at init to the positions (scale, then rotation, then
/// translation; SOFA's per-axis forms `sx sy sz`, `rx ry rz`, `dx dy dz` and the uniform `scale`
/// set the same), then `rotation2` and `translation2`, applied after the rest positions were
/// taken. A given `rest_position` is not transformed (as in SOFA). If `position` is empty, it is
/// taken from a topology in the same node (`useTopology`).
/// State: current positions x, rest positions x0 (constant today, saved so that a component
/// that moves them stays restorable), every deriv vector (velocity, force, dx, df).
template <class DataTypes>
class MechanicalObject : public MechanicalState<DataTypes> {
 public:
  using Coord = typename DataTypes::Coord;
  using Deriv = typename DataTypes::Deriv;

  MechanicalObject();

  void init() override;
  void saveState(StateArchive& out) const override;
  void restoreState(const StateArchive& in) override;

  Index size() const override { return static_cast<Index>(x_.size()); }
  Eigen::Map<Eigen::VectorXd> deriv(DerivVec id) override;
  Eigen::Map<const Eigen::VectorXd> deriv(DerivVec id) const override;
  void addToPosition(const Eigen::Ref<const Eigen::VectorXd>& dx, double factor) override;
  std::vector<Vec3> points() const override;
  std::string printPosition(int digits = 6) const override;
  std::string printVelocity(int digits = 6) const override;
  std::string printRestPosition(int digits = 6) const override;

  const std::vector<Coord>& x() const override { return x_; }
  std::vector<Coord>& x() override { return x_; }
  const std::vector<Coord>& x0() const override { return x0_; }
  const std::vector<Deriv>& vec(DerivVec id) const override { return vecs_[static_cast<int>(id)]; }
  std::vector<Deriv>& vec(DerivVec id) override { return vecs_[static_cast<int>(id)]; }

  /// The initial positions as given (after the transform), for tests.
  const std::vector<Coord>& initialPosition() const { return initial_x_; }

 private:
  Data<std::vector<Coord>> position_;
  Data<std::vector<Deriv>> velocity_;
  Data<std::vector<Coord>> rest_position_;
  Data<std::vector<Deriv>> external_force_;
  Data<Vec3> translation_;
  Data<Vec3> rotation_;
  Data<Vec3> scale_;
  Data<Index> size_;
  Data<double> rest_scale_;
  Data<Vec3> translation2_;
  Data<Vec3> rotation2_;
  Data<bool> use_topology_;
  // SOFA's one-number forms of the transforms (MechanicalObject::parse).
  Data<double> uniform_scale_, sx_, sy_, sz_, rx_, ry_, rz_, dx_, dy_, dz_;
  Data<double> rx2_, ry2_, rz2_, dx2_, dy2_, dz2_;
  /// A transform's vector from the vector field or its one-number forms (not both: an error).
  bool transformVector(const Data<Vec3>& vector, std::array<const Data<double>*, 3> parts,
                       double absent, Vec3& out);

  std::vector<Coord> x_;
  std::vector<Coord> x0_;
  std::array<std::vector<Deriv>, static_cast<int>(DerivVec::kCount)> vecs_;
  std::vector<Coord> initial_x_;
};

using Vec3MechanicalObject = MechanicalObject<Vec3Types>;
using Rigid3MechanicalObject = MechanicalObject<Rigid3Types>;

/// Rotation from SOFA's `rotation` attribute: Euler angles in degrees, applied about x, then y,
/// then z (fixed axes).
Quat rotationFromEulerDegrees(const Vec3& degrees);

}  // namespace haystack::components
