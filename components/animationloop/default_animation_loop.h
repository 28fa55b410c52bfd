#pragma once

#include "components/animationloop/step_check.h"
#include "framework/base_animation_loop.h"

namespace haystack::components {

/// One step of the scene (SOFA's DefaultAnimationLoop): begin-step events to every component,
/// each ODE solver integrates its subtree, time advances, the states are checked (StepCheck),
/// end-step events.
class DefaultAnimationLoop : public BaseAnimationLoop {
 public:
  void step(Node& root, double dt) override;
  /// Every ODE solver of the active part of the subtree integrates its objects, parents first.
  static void integrateActive(Node& node, double dt);

 private:
  StepCheck check_;
};

}  // namespace haystack::components
