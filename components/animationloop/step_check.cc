#include "components/animationloop/step_check.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace haystack::components {

namespace {

std::string at(const Vec3& p) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.4g, %.4g, %.4g) m", p.x(), p.y(), p.z());
  return text;
}
std::string metres(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g m", v);
  return text;
}

/// The first node of `state` with a position or a velocity that is not a finite number, as a
/// phrase; "" when there is none.
std::string firstNonFinite(const BaseMechanicalState& state, const std::vector<Vec3>& points) {
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite())
      return "the position of node " + std::to_string(i) + " is not a finite number";
  const auto v = state.deriv(DerivVec::kVelocity);
  const int dim = state.derivDim();
  for (Index k = 0; k < v.size(); ++k)
    if (!std::isfinite(v[k])) {
      const Index node = k / dim;
      return "the velocity of node " + std::to_string(node) +
             " is not a finite number (it was at " +
             (node < static_cast<Index>(points.size()) && points[node].allFinite()
                  ? at(points[node])
                  : std::string("a position that is not finite either")) +
             ")";
    }
  return "";
}

}  // namespace

void StepCheck::begin(Node& root) {
  std::size_t k = 0;
  root.forEachComponent([&](Component& c) {
    auto* state = dynamic_cast<BaseMechanicalState*>(&c);
    if (!state) return;
    if (k == before_.size()) before_.emplace_back();
    before_[k].first = state;
    before_[k].second = state->points();
    ++k;
  });
  before_.resize(k);
}

bool StepCheck::end(Node& root) {
  bool healthy = true;
  std::size_t k = 0;
  root.forEachComponent([&](Component& c) {
    auto* state = dynamic_cast<BaseMechanicalState*>(&c);
    if (!state) return;
    const std::size_t index = k++;
    const std::vector<Vec3> now = state->points();
    if (const std::string problem = firstNonFinite(*state, now); !problem.empty()) {
      state->error("the state is broken after the step: " + problem);
      healthy = false;
      return;
    }
    // The same states in the same order as at the step's start (no component is added in a
    // step); a state whose size changed is not compared.
    if (index >= before_.size() || before_[index].first != state) return;
    const std::vector<Vec3>& was = before_[index].second;
    if (was.size() != now.size() || now.size() < 2) return;
    Vec3 lo = was[0], hi = was[0], mean = Vec3::Zero();
    for (std::size_t i = 0; i < now.size(); ++i) {
      lo = lo.cwiseMin(was[i]);
      hi = hi.cwiseMax(was[i]);
      mean += (now[i] - was[i]) / static_cast<double>(now.size());
    }
    const double size = (hi - lo).norm();
    if (!(size > 0)) return;
    std::size_t worst = 0;
    double largest = 0;
    for (std::size_t i = 0; i < now.size(); ++i)
      if (const double d = (now[i] - was[i] - mean).norm(); d > largest) {
        largest = d;
        worst = i;
      }
    if (largest > size) {
      state->error("the state explodes: in one step node " + std::to_string(worst) + " moved " +
                   metres(largest) +
                   " relative to the state's mean motion, more than the state's size of " +
                   metres(size) + " (from " + at(was[worst]) + " to " + at(now[worst]) +
                   "): the loads or the time step are too large for the model");
      healthy = false;
    }
  });
  return healthy;
}

}  // namespace haystack::components
