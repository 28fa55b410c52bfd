#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace haystack {

/// Index of a node (vertex, DoF block) in a state or a mesh.
using Index = std::uint32_t;

using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

using Edge = std::array<Index, 2>;
using Triangle = std::array<Index, 3>;
using Quad = std::array<Index, 4>;
using Tetrahedron = std::array<Index, 4>;

/// A rigid frame: position of its origin and its orientation, both in the world frame.
/// Written in scenes as SOFA does: `x y z qx qy qz qw`.
struct Rigid3 {
  Vec3 center = Vec3::Zero();           // metres
  Quat orientation = Quat::Identity();  // unit quaternion

  bool operator==(const Rigid3& o) const {
    return center == o.center && orientation.coeffs() == o.orientation.coeffs();
  }
};

}  // namespace haystack
