#pragma once

#include "framework/component.h"

namespace haystack {

class Node;

/// Drives one time step of the whole scene (placed at the root).
class BaseAnimationLoop : public Component {
 public:
  /// Advances the scene below `root` by dt seconds, time included.
  virtual void step(Node& root, double dt) = 0;
};

}  // namespace haystack
