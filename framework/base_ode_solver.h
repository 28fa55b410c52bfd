#pragma once

#include "framework/component.h"

namespace haystack {

/// Integrates the mechanical states of its node's subtree over one time step.
class BaseOdeSolver : public Component {
 public:
  /// Advances the subtree by dt seconds.
  virtual void solve(double dt) = 0;
};

}  // namespace haystack
