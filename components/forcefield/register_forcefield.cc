#include "components/forcefield/beam_fem_force_field.h"
#include "components/forcefield/constant_force_field.h"
#include "components/forcefield/mesh_spring_force_field.h"
#include "components/forcefield/rest_shape_springs_force_field.h"
#include "components/forcefield/spring_force_field.h"
#include "components/forcefield/tetrahedron_fem_force_field.h"
#include "components/register_components.h"

namespace haystack::components {

void registerForceFieldComponents(Factory& factory) {
  factory.add<ConstantForceField<Vec3Types>>("ConstantForceField", "Vec3d",
                                             "a constant force on some nodes");
  factory.add<ConstantForceField<Rigid3Types>>("ConstantForceField", "Rigid3d");
  factory.add<StiffSpringForceField>("StiffSpringForceField", "Vec3d",
                                     "linear springs with axial damping");
  factory.add<SpringForceField>("SpringForceField", "Vec3d", "linear springs with axial damping");
  factory.add<MeshSpringForceField>("MeshSpringForceField", "Vec3d", "springs on mesh edges");
  factory.add<RestShapeSpringsForceField>("RestShapeSpringsForceField", "Vec3d",
                                          "springs pulling nodes back to their rest positions");
  factory.add<TetrahedronFEMForceField>("TetrahedronFEMForceField", "Vec3d",
                                        "linear or corotational elasticity on tetrahedra");
  factory.addAlias("TetrahedralCorotationalFEMForceField", "TetrahedronFEMForceField");
  factory.add<BeamFEMForceField>("BeamFEMForceField", "Rigid3d",
                                 "corotational Timoshenko beams on the edges of a topology");
}

}  // namespace haystack::components
