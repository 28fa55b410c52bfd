#include "components/constraint/tissue_point_locator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace haystack::components {

namespace {

/// Barycentric weights of p in the tetrahedron (x0, x1, x2, x3); false if it is flat.
bool barycentric(const std::array<Vec3, 4>& x, const Vec3& p, std::array<double, 4>& w) {
  Mat3 m;
  m << x[1] - x[0], x[2] - x[0], x[3] - x[0];
  Eigen::FullPivLU<Mat3> lu(m);
  if (!lu.isInvertible()) return false;
  const Vec3 b = lu.solve(p - x[0]);
  w = {1 - b.sum(), b[0], b[1], b[2]};
  return true;
}

}  // namespace

TissuePointLocator::TissuePointLocator(const MechanicalState<Vec3Types>& tissue,
                                       const TopologyContainer& topology, double spread_radius)
    : tissue_(&tissue), topology_(&topology), spread_radius_(spread_radius) {}

Vec3 TissuePointLocator::position(const TissuePoint& p) const {
  if (!p.patch.nodes.empty()) return p.patch.position(tissue_->x());
  Vec3 x = Vec3::Zero();
  for (int k = 0; k < 4; ++k) x += p.weights[k] * tissue_->x()[p.nodes[k]];
  return x;
}

Vec3 TissuePointLocator::position(const SurfacePoint& p) const {
  const auto& x = tissue_->x();
  if (!p.patch.nodes.empty()) return p.patch.position(x);
  const auto& tri = topology_->boundaryTriangles()[p.triangle];
  Vec3 out = Vec3::Zero();
  for (int k = 0; k < 3; ++k) out += p.weights[k] * x[tri[k]];
  return out;
}

TissuePoint TissuePointLocator::locate(const Vec3& p, Index hint, bool boxed) const {
  const auto& tets = topology_->tetrahedra();
  const auto& x = tissue_->x();
  TissuePoint best;
  best.weights.fill(-std::numeric_limits<double>::infinity());
  double best_min = -std::numeric_limits<double>::infinity();
  auto tryTet = [&](Index t) {
    const auto& tet = tets[t];
    if (boxed) {
      // Only a tetrahedron whose bounding box holds p can hold it (1 nm of slack: a weight of
      // -1e-9 is a distance of about 1e-11 m in centimetre elements): a cheap rejection.
      for (int c = 0; c < 3; ++c) {
        const double lo = std::min({x[tet[0]][c], x[tet[1]][c], x[tet[2]][c], x[tet[3]][c]});
        const double hi = std::max({x[tet[0]][c], x[tet[1]][c], x[tet[2]][c], x[tet[3]][c]});
        if (p[c] < lo - 1e-9 || p[c] > hi + 1e-9) return false;
      }
    }
    std::array<double, 4> w;
    if (!barycentric({x[tet[0]], x[tet[1]], x[tet[2]], x[tet[3]]}, p, w)) return false;
    const double least = *std::min_element(w.begin(), w.end());
    if (least > best_min) {
      best_min = least;
      best = {t, {tet[0], tet[1], tet[2], tet[3]}, w, {}};
    }
    return least >= -1e-12;
  };
  if (hint < tets.size() && tryTet(hint)) return best;
  for (Index t = 0; t < tets.size(); ++t)
    if (tryTet(t)) return best;
  return best;
}

std::optional<TissuePoint> TissuePointLocator::containing(const Vec3& p, Index hint) const {
  TissuePoint found = locate(p, hint, true);
  if (*std::min_element(found.weights.begin(), found.weights.end()) < -1e-9) return std::nullopt;
  return found;
}

TissuePoint TissuePointLocator::nearest(const Vec3& p, Index hint) const {
  if (auto inside = containing(p, hint)) return *inside;
  return locate(p, hint, false);
}

TissuePoint TissuePointLocator::spread(TissuePoint point) const {
  point.patch = {};
  if (spread_radius_ > 0)
    if (auto patch = spreadOverBall(tissue_->x(), position(point), spread_radius_))
      point.patch = std::move(*patch);
  return point;
}

std::optional<SurfacePoint> TissuePointLocator::alongAxis(const Vec3& tip, const Vec3& axis) const {
  const auto& x = tissue_->x();
  const auto& triangles = topology_->boundaryTriangles();
  double best_t = std::numeric_limits<double>::infinity();
  std::optional<SurfacePoint> contact;
  for (Index i = 0; i < triangles.size(); ++i) {
    const auto& tri = triangles[i];
    const Vec3 a = x[tri[0]], b = x[tri[1]], c = x[tri[2]];
    const Vec3 n = (b - a).cross(c - a);
    const double facing = n.dot(axis);
    if (!(facing < 0)) continue;
    const double t = n.dot(a - tip) / facing;
    if (std::abs(t) >= best_t) continue;
    const Vec3 q = tip + t * axis;
    // Barycentric weights of q; inside up to a tolerance (the axis through an edge or a vertex).
    const double area = n.squaredNorm();
    const double wa = (c - b).cross(q - b).dot(n) / area;
    const double wb = (a - c).cross(q - c).dot(n) / area;
    const double wc = 1 - wa - wb;
    if (wa < -1e-9 || wb < -1e-9 || wc < -1e-9) continue;
    best_t = std::abs(t);
    contact = SurfacePoint{i, {wa, wb, wc}, {}};
  }
  if (contact && spread_radius_ > 0) {
    const auto& tri = triangles[contact->triangle];
    Vec3 q = Vec3::Zero();
    for (int k = 0; k < 3; ++k) q += contact->weights[k] * x[tri[k]];
    if (auto patch = spreadOverBall(x, q, spread_radius_)) contact->patch = std::move(*patch);
  }
  return contact;
}

}  // namespace haystack::components
