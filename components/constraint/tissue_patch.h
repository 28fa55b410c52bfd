#pragma once

#include <optional>
#include <vector>

#include "framework/types.h"

namespace haystack::components {

/// A load spread over the tissue around a point: nodes and weights such that the nodal forces
/// w_k F are statically equivalent to the force F at the point p (same resultant, no moment about
/// p: Σ w_k = 1 and Σ w_k x_k = p), and the point's motion is the weighted motion of the nodes
/// (the transpose). Used by NeedleInsertionConstraint (spreadRadius): a force on one material
/// point of a tetrahedral mesh is a point load, whose displacement grows without bound as the
/// mesh is refined (u ~ F / (E h) under the load, h the element size); spread over a ball of a
/// fixed radius it converges, and a surface under the needle moves as a patch does.
struct TissuePatch {
  std::vector<Index> nodes;
  std::vector<double> weights;  // dimensionless, sum 1; some may be negative (see below)
  /// Σ w_k x_k, m.
  Vec3 position(const std::vector<Vec3>& x) const;
};

/// Moving-least-squares weights with a linear basis (Belytschko et al. 1994) and the compact
/// kernel φ(r) = (1 − r²/R²)², over the nodes x_k within `radius` R of p:
///   w_k = φ_k [1, (x_k − p)ᵀ] M⁻¹ [1, 0, 0, 0]ᵀ,   M = Σ_k φ_k [1; x_k − p] [1, (x_k − p)ᵀ].
/// They reproduce affine fields exactly (the two equalities above), are smooth in p and largest
/// near it; where the ball is cut by the tissue's boundary they extrapolate, and some weights may
/// be negative. std::nullopt when fewer than 4 nodes fall in the ball or they are nearly coplanar
/// (M's reciprocal condition number below 1e-8): the caller keeps the barycentric point.
/// x: node positions, m; p: the point, m; radius > 0, m.
std::optional<TissuePatch> spreadOverBall(const std::vector<Vec3>& x, const Vec3& p, double radius);

}  // namespace haystack::components
