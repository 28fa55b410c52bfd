#pragma once

#include <vector>

#include "framework/base_mass.h"
#include "framework/base_topology.h"
#include "framework/data.h"
#include "framework/link.h"

namespace haystack::components {

/// The mass matrix of linear tetrahedra (SOFA's MeshMatrixMass): consistent, with
/// M_ij = ρ V (1 + δ_ij) / 20 per element, or lumped (`lumping`), ρ V / 4 per node.
/// Give `massDensity` (kg/m³) or `totalMass` (kg), not both.
class MeshMatrixMass : public BaseMass {
 public:
  MeshMatrixMass();
  void init() override;

  BaseMechanicalState* state() const override { return mstate_.get(); }
  void addMDx(double factor) override;
  void addToMatrix(MatrixAccumulator& matrix, double factor) override;
  void addGravityForce(const Vec3& gravity) override;
  double kineticEnergy() const override;
  double totalMass() const override { return total_; }
  /// Lumped mass of each node (row sums of M), kg.
  const std::vector<double>& nodeMasses() const { return node_masses_; }

 private:
  Data<double> mass_density_;
  Data<double> total_mass_;
  Data<bool> lumping_;
  Link<MechanicalState<Vec3Types>> mstate_;
  Link<BaseTopology> topology_;
  std::vector<double> node_masses_;     // kg
  std::vector<double> element_masses_;  // ρ V per tetrahedron, kg
  double total_ = 0;
};

}  // namespace haystack::components
