#include "components/constraint/needle_shaft.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace haystack::components {

std::optional<NeedleShaft> NeedleShaft::atRest(const MechanicalState<Rigid3Types>& needle,
                                               std::string& error) {
  const auto& x0 = needle.x0();
  if (x0.size() < 2) {
    error = needle.path() + " has " + std::to_string(x0.size()) +
            " node(s); the shaft needs at least 2";
    return std::nullopt;
  }
  NeedleShaft shaft;
  shaft.needle_ = &needle;
  shaft.arc_.assign(x0.size(), 0.0);
  for (std::size_t i = 1; i < x0.size(); ++i) {
    const double length = (x0[i].center - x0[i - 1].center).norm();
    if (!(length > 0)) {
      error = "nodes " + std::to_string(i - 1) + " and " + std::to_string(i) + " of " +
              needle.path() + " coincide at rest";
      return std::nullopt;
    }
    shaft.arc_[i] = shaft.arc_[i - 1] + length;
  }
  const Vec3 rest_axis = (x0.back().center - x0[x0.size() - 2].center).normalized();
  int least = 0;
  for (int c = 1; c < 3; ++c)
    if (std::abs(rest_axis[c]) < std::abs(rest_axis[least])) least = c;
  shaft.lateral_reference_ = Vec3::Unit(least);
  return shaft;
}

Vec3 NeedleShaft::tip() const { return needle_->x()[needle_->size() - 1].center; }

Vec3 NeedleShaft::elementAxis(Index element) const {
  const auto& x = needle_->x();
  return (x[element + 1].center - x[element].center).normalized();
}

NeedlePoint NeedleShaft::pointAt(double sigma) const {
  const Index last = static_cast<Index>(arc_.size() - 2);
  Index e = 0;
  while (e < last && sigma > arc_[e + 1]) ++e;
  const double s = (sigma - arc_[e]) / (arc_[e + 1] - arc_[e]);
  return {e, std::clamp(s, 0.0, 1.0)};
}

Vec3 NeedleShaft::position(const NeedlePoint& p) const {
  const auto& x = needle_->x();
  return (1 - p.s) * x[p.element].center + p.s * x[p.element + 1].center;
}

double NeedleShaft::project(const Vec3& p) const {
  const auto& x = needle_->x();
  double best_sigma = 0, best_distance = std::numeric_limits<double>::infinity();
  for (std::size_t e = 0; e + 1 < x.size(); ++e) {
    const Vec3 a = x[e].center, ab = x[e + 1].center - a;
    const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    const double distance = (a + t * ab - p).squaredNorm();
    if (distance < best_distance) {
      best_distance = distance;
      best_sigma = arc_[e] + t * (arc_[e + 1] - arc_[e]);
    }
  }
  return best_sigma;
}

Vec3 NeedleShaft::lateralDirection(const Vec3& axis) const {
  return axis.cross(lateral_reference_).normalized();
}

}  // namespace haystack::components
