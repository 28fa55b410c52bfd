#pragma once

#include <vector>

#include "framework/base_mass.h"
#include "framework/base_topology.h"
#include "framework/data.h"
#include "framework/link.h"

namespace haystack::components {

/// A lumped (diagonal) mass over a mesh (SOFA's DiagonalMass, Vec3d): each element gives an equal
/// share of its mass to its nodes. The elements are those of highest dimension in the topology:
/// tetrahedra (massDensity in kg/m³), else triangles (kg/m²), else edges (kg/m).
/// Give exactly one of `massDensity`, `totalMass` (spread in proportion to the lumped measure) or
/// `vertexMass` (one value per node).
class DiagonalMass : public BaseMass {
 public:
  DiagonalMass();
  void init() override;

  BaseMechanicalState* state() const override { return mstate_.get(); }
  void addMDx(double factor) override;
  void addToMatrix(MatrixAccumulator& matrix, double factor) override;
  void addGravityForce(const Vec3& gravity) override;
  double kineticEnergy() const override;
  double totalMass() const override;
  /// Mass of each node, kg (n).
  const std::vector<double>& nodeMasses() const { return node_masses_; }

 private:
  Data<double> mass_density_;
  Data<double> total_mass_;
  Data<std::vector<double>> vertex_mass_;
  Link<MechanicalState<Vec3Types>> mstate_;
  Link<BaseTopology> topology_;
  std::vector<double> node_masses_;  // kg
};

}  // namespace haystack::components
