#include "components/mapping/barycentric_mapping.h"
#include "components/mapping/identity_mapping.h"
#include "components/register_components.h"

namespace haystack::components {

void registerMappingComponents(Factory& factory) {
  factory.add<IdentityMapping>("IdentityMapping", "Vec3d", "the output points are the input's");
  factory.add<BarycentricMapping>("BarycentricMapping", "Vec3d",
                                  "output points embedded in the input's tetrahedra");
  // SOFA writes the input and output types: template="Vec3d,Vec3d".
  factory.addTemplateAlias("Vec3d,Vec3d", "Vec3d");
  factory.addTemplateAlias("Vec3,Vec3", "Vec3d");
}

}  // namespace haystack::components
