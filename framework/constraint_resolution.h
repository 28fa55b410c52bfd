#pragma once

#include <Eigen/Core>

#include "framework/error.h"

namespace haystack {

// Conventions shared by every constraint law and by the Gauss-Seidel solver
// (projected_gauss_seidel.h):
//
// - A constraint row i has a violation d_i, in m: what its law wants to be 0 (a bilateral row) or
//   ≥ 0 (a unilateral row: a gap, positive when the bodies are apart).
// - The violations depend linearly on the constraint forces λ (N): d = d_free + W λ, where d_free
//   are the violations after the free motion (λ = 0) and W = H A⁻¹ Hᵀ (m/N, times the time-step
//   factors of the integrator) is the compliance in constraint space, symmetric positive
//   semi-definite.
// - λ_i > 0 pushes the bodies apart along row i: it increases d_i (W_ii ≥ 0).
//
// A law is one block of consecutive rows (a contact's normal and tangents, a bilateral point) and
// its admissible forces, as SOFA's ConstraintResolution. The solver hands it the block's current
// violation and diagonal block of W; the law updates the block's forces so that it holds for this
// block with the other blocks' forces fixed.

/// One block of consecutive constraint rows and its law.
class ConstraintResolution {
 public:
  /// size: number of rows of the block, ≥ 1.
  explicit ConstraintResolution(int size) : size_(size) {
    HAYSTACK_ASSERT(size >= 1, "a constraint block has at least one row");
  }
  virtual ~ConstraintResolution() = default;
  ConstraintResolution(const ConstraintResolution&) = delete;
  ConstraintResolution& operator=(const ConstraintResolution&) = delete;

  /// Number of rows of the block.
  int size() const { return size_; }

  /// Local solve. w_block (size x size, m/N): the block's diagonal block W_jj. d (size, m): the
  /// block's current violations, including the effect of the current forces (d = d_free + W λ).
  /// f (size, N): in, the block's current forces; out, forces for which the law holds on this
  /// block with all other forces fixed (the violations then being d + W_jj (f_out − f_in)).
  virtual void resolve(const Eigen::Ref<const Eigen::MatrixXd>& w_block,
                       const Eigen::Ref<const Eigen::VectorXd>& d,
                       Eigen::Ref<Eigen::VectorXd> f) = 0;

  /// Moves f (size, N) onto the law's admissible forces (λ ≥ 0 for a contact, inside the friction
  /// cone, within a threshold), leaving admissible forces unchanged. The solver uses it on a warm
  /// start and after an over-relaxed update, which may leave the admissible set.
  virtual void project(Eigen::Ref<Eigen::VectorXd> f) const = 0;
  /// Whether the law is a box: each row on its own, lo_i ≤ λ_i ≤ hi_i, with d_i = 0 strictly
  /// inside, d_i ≥ 0 at lo_i and d_i ≤ 0 at hi_i (bounds in N, possibly infinite). The laws of
  /// such blocks are the optimality conditions of a box-constrained quadratic program, which an
  /// active-set solve finishes exactly (active_set_refinement.h); it then fills lo and hi (size()
  /// each). The default: not a box (a friction cone couples its rows).
  virtual bool boxBounds(Eigen::Ref<Eigen::VectorXd> /*lo*/,
                         Eigen::Ref<Eigen::VectorXd> /*hi*/) const {
    return false;
  }
  /// Whether the law is a Coulomb contact: three rows, the normal then two tangents (the
  /// tangential violations being the slip), 0 ≤ λ_n ≤ λ_max (d_n ≥ 0 at 0, d_n ≤ 0 at λ_max,
  /// d_n = 0 between), |λ_t| ≤ μ λ_n, the slip zero inside the disc (sticking) and opposite to λ_t
  /// on its boundary (sliding). The active-set solve (active_set_refinement.h) then takes the
  /// block as apart, sticking or sliding along a direction and updates that state from the forces
  /// and the slip; it fills mu (μ, dimensionless) and max_normal (λ_max, N). The default: not one.
  virtual bool coulombContact(double& /*mu*/, double& /*max_normal*/) const { return false; }

 private:
  int size_;
};

}  // namespace haystack
