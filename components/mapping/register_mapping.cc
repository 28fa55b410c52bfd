#include "components/mapping/barycentric_mapping.h"
#include "components/mapping/identity_mapping.h"
#include "components/mapping/rigid_mapping.h"
#include "components/register_components.h"

namespace haystack::components {

void registerMappingComponents(Factory& factory) {
  factory.add<IdentityMapping>("IdentityMapping", "Vec3d", "the output points are the input's");
  factory.add<BarycentricMapping>("BarycentricMapping", "Vec3d",
                                  "output points embedded in the input's tetrahedra");
  factory.add<RigidMapping>("RigidMapping", "Rigid3d,Vec3d",
                            "output points carried by rigid frames");
  // SOFA writes the input and output types: template="Vec3d,Vec3d".
  factory.addTemplateAlias("Vec3d,Vec3d", "Vec3d");
  factory.addTemplateAlias("Vec3,Vec3", "Vec3d");
  for (const char* spelling : {"Rigid3,Vec3", "Rigid3,Vec3d", "Rigid3d,Vec3", "Rigid,Vec3"})
    factory.addTemplateAlias(spelling, "Rigid3d,Vec3d");
}

}  // namespace haystack::components
