#include "components/mass/diagonal_mass.h"
#include "components/mass/mesh_matrix_mass.h"
#include "components/mass/uniform_mass.h"
#include "components/register_components.h"

namespace haystack::components {

void registerMassComponents(Factory& factory) {
  factory.add<UniformMass<Vec3Types>>("UniformMass", "Vec3d", "the same mass at every node");
  factory.add<UniformMass<Rigid3Types>>("UniformMass", "Rigid3d");
  factory.add<DiagonalMass>("DiagonalMass", "Vec3d", "lumped mass from a density over a mesh");
  factory.add<MeshMatrixMass>("MeshMatrixMass", "Vec3d", "consistent or lumped tetrahedral mass");
}

}  // namespace haystack::components
