#include "components/animationloop/default_animation_loop.h"
#include "components/animationloop/free_motion_animation_loop.h"
#include "components/register_components.h"

namespace haystack::components {

void registerAnimationLoopComponents(Factory& factory) {
  factory.add<DefaultAnimationLoop>("DefaultAnimationLoop", "", "solvers one after the other");
  factory.add<FreeMotionAnimationLoop>(
      "FreeMotionAnimationLoop", "",
      "free motion, then constraint forces by Gauss-Seidel, then the corrective motion");
}

}  // namespace haystack::components
