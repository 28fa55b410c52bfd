#include "components/controller/needle_insertion_controller.h"
#include "components/register_components.h"

namespace haystack::components {

void registerControllerComponents(Factory& factory) {
  factory.add<NeedleInsertionController>(
      "NeedleInsertionController", "Rigid3d",
      "pushes a needle's base along a line at a set speed; stops at a depth or past a target");
}

}  // namespace haystack::components
