#pragma once

#include "framework/types.h"

namespace haystack {

/// Points in 3D: position and velocity are 3-vectors (metres, m/s).
struct Vec3Types {
  using Coord = Vec3;
  using Deriv = Vec3;
  static constexpr int kDerivDim = 3;
  static constexpr int kCoordDim = 3;
  static constexpr const char* kName = "Vec3d";
  static Vec3 point(const Coord& x) { return x; }
  /// x ⊕ dx
  static void addTo(Coord& x, const Deriv& dx, double factor) { x += factor * dx; }
};

/// Rigid frames: a position and an orientation; velocity (v, ω) is a 6-vector, linear velocity
/// of the origin then angular velocity, both in the world frame (m/s, rad/s).
struct Rigid3Types {
  using Coord = Rigid3;
  using Deriv = Vec6;
  static constexpr int kDerivDim = 6;
  static constexpr int kCoordDim = 7;
  static constexpr const char* kName = "Rigid3d";
  static Vec3 point(const Coord& x) { return x.center; }
  /// Translates by factor·dx[0..2] and rotates by the rotation vector factor·dx[3..5] (world).
  static void addTo(Coord& x, const Deriv& dx, double factor) {
    x.center += factor * dx.head<3>();
    const Vec3 w = factor * dx.tail<3>();
    const double angle = w.norm();
    if (angle > 0) {
      x.orientation = (Quat(Eigen::AngleAxisd(angle, w / angle)) * x.orientation).normalized();
    }
  }
};

}  // namespace haystack
