#include "components/register_components.h"
#include "components/state/mechanical_object.h"

namespace haystack::components {

void registerStateComponents(Factory& factory) {
  factory.add<Vec3MechanicalObject>("MechanicalObject", "Vec3d",
                                    "degrees of freedom: points or rigid frames");
  factory.add<Rigid3MechanicalObject>("MechanicalObject", "Rigid3d");
}

}  // namespace haystack::components
