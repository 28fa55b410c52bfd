#include "components/constraint/tissue_patch.h"

#include <Eigen/Dense>

namespace haystack::components {

Vec3 TissuePatch::position(const std::vector<Vec3>& x) const {
  Vec3 p = Vec3::Zero();
  for (std::size_t k = 0; k < nodes.size(); ++k) p += weights[k] * x[nodes[k]];
  return p;
}

std::optional<TissuePatch> spreadOverBall(const std::vector<Vec3>& x, const Vec3& p,
                                          double radius) {
  const double r2 = radius * radius;
  TissuePatch patch;
  std::vector<double> kernel;
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  for (std::size_t k = 0; k < x.size(); ++k) {
    const Vec3 offset = x[k] - p;
    const double q = offset.squaredNorm() / r2;
    if (q >= 1) continue;
    const double phi = (1 - q) * (1 - q);
    // Offsets in units of R: M's entries are then all of order 1.
    Eigen::Vector4d basis(1, offset.x() / radius, offset.y() / radius, offset.z() / radius);
    m.noalias() += phi * basis * basis.transpose();
    patch.nodes.push_back(static_cast<Index>(k));
    kernel.push_back(phi);
  }
  if (patch.nodes.size() < 4) return std::nullopt;
  const Eigen::LDLT<Eigen::Matrix4d> ldlt(m);
  if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-8)) return std::nullopt;
  const Eigen::Vector4d a = ldlt.solve(Eigen::Vector4d::UnitX());
  patch.weights.resize(patch.nodes.size());
  for (std::size_t k = 0; k < patch.nodes.size(); ++k) {
    const Vec3 offset = (x[patch.nodes[k]] - p) / radius;
    patch.weights[k] = kernel[k] * (a[0] + offset.dot(a.tail<3>()));
  }
  return patch;
}

}  // namespace haystack::components
