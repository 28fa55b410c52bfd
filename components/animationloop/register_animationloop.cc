#include "components/animationloop/default_animation_loop.h"
#include "components/register_components.h"

namespace haystack::components {

void registerAnimationLoopComponents(Factory& factory) {
  factory.add<DefaultAnimationLoop>("DefaultAnimationLoop", "", "solvers one after the other");
}

}  // namespace haystack::components
