#include "components/engine/box_roi.h"
#include "components/engine/complementary_roi.h"
#include "components/engine/sphere_roi.h"
#include "components/register_components.h"

namespace haystack::components {

void registerEngineComponents(Factory& factory) {
  // The engines read points only, so one class serves every template a SOFA scene may name.
  factory.add<BoxROI>("BoxROI", "Vec3d", "selects the points inside axis-aligned boxes");
  factory.add<BoxROI>("BoxROI", "Rigid3d");
  factory.add<SphereROI>("SphereROI", "Vec3d", "selects the points inside balls");
  factory.add<SphereROI>("SphereROI", "Rigid3d");
  factory.add<ComplementaryROI>("ComplementaryROI", "Vec3d",
                                "selects the points that are in none of the given index sets");
  factory.add<ComplementaryROI>("ComplementaryROI", "Rigid3d");
}

}  // namespace haystack::components
