#include "plugins/planning/planning_types.h"

#include <algorithm>
#include <cmath>

namespace haystack::planning {

DirectionAngles directionAngles(const Vec3& v) {
  DirectionAngles a;
  a.tilt = std::acos(std::clamp(-v.z(), -1.0, 1.0));
  const double horizontal = std::hypot(v.x(), v.y());
  a.azimuth = horizontal > 0 ? std::atan2(v.y(), v.x()) : 0.0;
  return a;
}

Vec3 directionFromAngles(const DirectionAngles& a) {
  return Vec3(std::sin(a.tilt) * std::cos(a.azimuth), std::sin(a.tilt) * std::sin(a.azimuth),
              -std::cos(a.tilt));
}

double weightedCost(const CostTerms& t, const std::array<double, 4>& w) {
  const double sum = w[0] + w[1] + w[2] + w[3];
  return (w[0] * t.vessels + w[1] * t.bones + w[2] * t.ablation + w[3] * t.depth) / sum;
}

double depthCost(double depth, double max_depth) { return std::clamp(depth / max_depth, 0.0, 1.0); }

const char* outcomeName(Outcome outcome) {
  switch (outcome) {
    case Outcome::kReachedTarget:
      return "reached target";
    case Outcome::kMissedTarget:
      return "missed target";
    case Outcome::kHitObstacle:
      return "hit obstacle";
    case Outcome::kFailed:
      return "failed";
  }
  return "?";
}

}  // namespace haystack::planning
