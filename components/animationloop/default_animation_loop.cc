#include "components/animationloop/default_animation_loop.h"

#include "framework/base_ode_solver.h"
#include "framework/node.h"

namespace haystack::components {

void DefaultAnimationLoop::integrateActive(Node& node, double dt) {
  if (!node.isActive()) return;
  for (auto* solver : node.getAll<BaseOdeSolver>()) solver->solve(dt);
  for (const auto& child : node.children()) integrateActive(*child, dt);
}

void DefaultAnimationLoop::step(Node& root, double dt) {
  const double t = root.time();
  check_.begin(root);
  root.forEachComponent([&](Component& c) { c.onBeginStep(t, dt); });
  integrateActive(root, dt);
  root.setTime(t + dt);
  if (!check_.end(root)) return;  // a broken state: no end-step event acts on it
  root.forEachComponent([&](Component& c) { c.onEndStep(t + dt, dt); });
  root.forEachComponent([&](Component& c) { c.onStepCompleted(t + dt, dt); });
}

}  // namespace haystack::components
