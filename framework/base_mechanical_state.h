#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "framework/component.h"
#include "framework/state_types.h"

namespace haystack {

/// The vectors of derivative size (one Deriv per node) that a mechanical state keeps.
enum class DerivVec {
  kVelocity,  // v, m/s (rad/s for rotations)
  kForce,     // f, N (N·m for torques), accumulated by force fields
  kDx,        // input of matrix-vector products (dx, or dv)
  kDf,        // output of matrix-vector products
  kCount
};

/// The degrees of freedom of one object, untyped: what solvers and the scene graph see.
/// Deriv vectors are stored contiguously and seen as flat vectors of size numDofs().
class BaseMechanicalState : public Component {
 public:
  /// Number of nodes (points or frames).
  virtual Index size() const = 0;
  /// Degrees of freedom per node: 3 (Vec3d) or 6 (Rigid3d).
  virtual int derivDim() const = 0;
  Index numDofs() const { return size() * static_cast<Index>(derivDim()); }

  /// A deriv vector as a flat (numDofs()) vector, in place.
  virtual Eigen::Map<Eigen::VectorXd> deriv(DerivVec id) = 0;
  virtual Eigen::Map<const Eigen::VectorXd> deriv(DerivVec id) const = 0;
  void clear(DerivVec id) { deriv(id).setZero(); }

  /// x ← x ⊕ factor·dx, dx flat of size numDofs() (Rigid3d: rotation vectors in the world frame).
  virtual void addToPosition(const Eigen::Ref<const Eigen::VectorXd>& dx, double factor) = 0;

  /// The node origins (n x 3), metres, world frame: for output and geometric queries.
  virtual std::vector<Vec3> points() const = 0;
  /// Current positions, velocities and rest positions in the scene syntax, with `digits`
  /// significant digits (6 is what SOFA's WriteState writes; 17 reads back exactly).
  virtual std::string printPosition(int digits = 6) const = 0;
  virtual std::string printVelocity(int digits = 6) const = 0;
  virtual std::string printRestPosition(int digits = 6) const = 0;
};

/// A mechanical state with typed access for force fields, masses and constraints.
template <class DataTypes>
class MechanicalState : public BaseMechanicalState {
 public:
  using Coord = typename DataTypes::Coord;
  using Deriv = typename DataTypes::Deriv;

  int derivDim() const override { return DataTypes::kDerivDim; }

  /// Current positions, (size()), world frame.
  virtual const std::vector<Coord>& x() const = 0;
  virtual std::vector<Coord>& x() = 0;
  /// Positions at rest (reference configuration for elastic forces).
  virtual const std::vector<Coord>& x0() const = 0;
  virtual const std::vector<Deriv>& vec(DerivVec id) const = 0;
  virtual std::vector<Deriv>& vec(DerivVec id) = 0;

  const std::vector<Deriv>& v() const { return vec(DerivVec::kVelocity); }
  std::vector<Deriv>& f() { return vec(DerivVec::kForce); }
};

using Vec3State = MechanicalState<Vec3Types>;
using Rigid3State = MechanicalState<Rigid3Types>;

}  // namespace haystack
