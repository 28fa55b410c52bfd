#include "components/controller/needle_insertion_controller.h"
#include "components/controller/urdf_needle_guide.h"
#include "components/register_components.h"

namespace haystack::components {

void registerControllerComponents(Factory& factory) {
  factory.add<NeedleInsertionController>(
      "NeedleInsertionController", "Rigid3d",
      "pushes a needle's base along a line at a set speed; stops at a depth or past a target");
  factory.add<URDFNeedleGuide>(
      "URDFNeedleGuide", "",
      "places a needle from a URDF guide: radius and length from its link's cylinder, the "
      "insertion settings (entry point, angles, depth) as joint values");
}

}  // namespace haystack::components
