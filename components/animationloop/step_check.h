#pragma once

#include <utility>
#include <vector>

#include "framework/base_mechanical_state.h"
#include "framework/node.h"
#include "framework/types.h"

namespace haystack::components {

/// What the animation loops check of every mechanical state on every step, before the end-step
/// events (so that no controller, exporter or publisher acts on a broken state): positions and
/// velocities that are not finite numbers, and a state that explodes — a node whose motion in the
/// step, less the state's mean motion (a rigid or falling body moves as a whole), exceeds the
/// state's size (the diagonal of its bounding box at the step's start). Each failure is reported
/// as an error of the state, naming the node and where it is; Scene::step() then throws.
class StepCheck {
 public:
  /// Before the step: the states' positions.
  void begin(Node& root);
  /// After the integration and the constraints. Returns false after reporting a failure.
  bool end(Node& root);

 private:
  std::vector<std::pair<BaseMechanicalState*, std::vector<Vec3>>> before_;
};

}  // namespace haystack::components
