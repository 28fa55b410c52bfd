#pragma once

#include <limits>

#include <Eigen/Core>

#include "framework/constraint_resolution.h"

namespace haystack::components {

// The laws of constraint blocks; the interface and its conventions are in
// framework/constraint_resolution.h.
using haystack::ConstraintResolution;

/// A unilateral contact, one row: λ ≥ 0, d ≥ 0, λ d = 0 (Signorini). With a maximal force λ_max
/// the contact gives way: λ ≤ λ_max, and at λ = λ_max the gap may stay negative (the tip presses
/// into a surface harder than it can resist: the puncture law).
class UnilateralResolution final : public ConstraintResolution {
 public:
  /// max_force: λ_max in N, ≥ 0; infinite (the default) for a contact that never gives way.
  explicit UnilateralResolution(double max_force = std::numeric_limits<double>::infinity());
  /// λ_max, in N.
  double maxForce() const { return max_force_; }

  void resolve(const Eigen::Ref<const Eigen::MatrixXd>& w_block,
               const Eigen::Ref<const Eigen::VectorXd>& d, Eigen::Ref<Eigen::VectorXd> f) override;
  void project(Eigen::Ref<Eigen::VectorXd> f) const override;
  bool boxBounds(Eigen::Ref<Eigen::VectorXd> lo, Eigen::Ref<Eigen::VectorXd> hi) const override;

 private:
  double max_force_;
};

/// A unilateral contact with Coulomb friction, three rows: the normal n, then two tangents t1, t2
/// (the tangential violations are the slip along them, in m). λ_n as UnilateralResolution;
/// |λ_t| ≤ μ λ_n; sticking (d_t = 0) inside the disc, sliding on its boundary with λ_t opposite to
/// the slip (λ_t = −μ λ_n d_t / |d_t|, maximal dissipation).
///
/// Block approach after SOFA's UnilateralConstraintResolutionWithFriction: the normal first, with
/// the tangential forces fixed; then the tangential forces with the normal one fixed, from the 2x2
/// block W_tt. The tangential step solves that 2D problem exactly: the sticking force λ_t − W_tt⁻¹
/// d_t if it lies in the disc, otherwise the point of the circle |λ_t| = μ λ_n where the slip is
/// opposite to the force (a 2D trust-region problem, a few Newton steps). SOFA takes a scalar
/// step 2 / (W_t1t1 + W_t2t2) instead and projects radially: the same solution at convergence,
/// reached in more sweeps when W_tt is anisotropic. Projecting the exact 2x2 sticking force
/// radially would be wrong: for an anisotropic W_tt the force would not oppose the slip.
///
/// With a maximal normal force λ_max (as UnilateralResolution's) the contact gives way along the
/// normal at λ_n = λ_max, and the friction disc is then |λ_t| ≤ μ λ_max.
class UnilateralWithFrictionResolution final : public ConstraintResolution {
 public:
  /// mu: Coulomb friction coefficient μ, dimensionless, ≥ 0 (0: frictionless). max_force: λ_max
  /// in N, ≥ 0; infinite (the default) for a contact that never gives way.
  explicit UnilateralWithFrictionResolution(
      double mu, double max_force = std::numeric_limits<double>::infinity());
  /// μ.
  double frictionCoefficient() const { return mu_; }
  /// λ_max, in N.
  double maxForce() const { return max_force_; }

  void resolve(const Eigen::Ref<const Eigen::MatrixXd>& w_block,
               const Eigen::Ref<const Eigen::VectorXd>& d, Eigen::Ref<Eigen::VectorXd> f) override;
  void project(Eigen::Ref<Eigen::VectorXd> f) const override;
  bool coulombContact(double& mu, double& max_normal) const override;

 private:
  double mu_;
  double max_force_;
};

/// A bilateral constraint, n rows: d = 0 with λ free. Local solve λ ← λ − W_jj⁻¹ d. A singular
/// W_jj (redundant rows, or rows that move nothing) is solved with its pseudo-inverse, eigenvalues
/// below 1e-12 of the largest counting as zero: redundant rows then share the force, and the part
/// of d no force can change is left as it is (computeViolations shows it). rankDeficient() reports
/// that case so that the component that built the rows can say so.
class BilateralResolution final : public ConstraintResolution {
 public:
  /// size: number of rows, ≥ 1.
  explicit BilateralResolution(int size);

  /// Whether the last W_jj that resolve() saw was singular (treated with its pseudo-inverse).
  bool rankDeficient() const { return rank_deficient_; }

  void resolve(const Eigen::Ref<const Eigen::MatrixXd>& w_block,
               const Eigen::Ref<const Eigen::VectorXd>& d, Eigen::Ref<Eigen::VectorXd> f) override;
  void project(Eigen::Ref<Eigen::VectorXd> /*f*/) const override {}
  bool boxBounds(Eigen::Ref<Eigen::VectorXd> lo, Eigen::Ref<Eigen::VectorXd> hi) const override;

 private:
  // W_jj does not change during a solve: its pseudo-inverse is computed once per distinct W_jj.
  Eigen::MatrixXd factored_w_;
  Eigen::MatrixXd inverse_w_;
  bool rank_deficient_ = false;
};

/// Stick/slip with a force threshold T, one row (tissue friction along the needle shaft, cutting
/// at the tip): bilateral (d = 0) while the force needed stays within the threshold (stick);
/// otherwise the force saturates at the threshold, in the direction that opposes the violation,
/// and the violation remains (slip): λ = T with d ≤ 0, or λ = −T with d ≥ 0.
///
/// Sidedness: friction resists motion both ways (kBothDirections: λ ∈ [−T, T]); the tissue at the
/// tip resists the needle's advance only, since on retraction the tip leaves the path it has cut
/// (kPositiveOnly: λ ∈ [0, T], or kNegativeOnly: λ ∈ [−T, 0], whichever way the row is oriented).
/// A one-sided threshold is the same law as a UnilateralResolution with maximal force T: at λ = 0
/// the row moves freely in the unresisted direction.
class ThresholdResolution final : public ConstraintResolution {
 public:
  enum class Sides {
    kBothDirections,  ///< λ ∈ [−T, T]
    kPositiveOnly,    ///< λ ∈ [0, T]
    kNegativeOnly,    ///< λ ∈ [−T, 0]
  };
  /// threshold: T in N, ≥ 0.
  explicit ThresholdResolution(double threshold, Sides sides = Sides::kBothDirections);
  /// T, in N.
  double threshold() const { return threshold_; }
  Sides sides() const { return sides_; }

  void resolve(const Eigen::Ref<const Eigen::MatrixXd>& w_block,
               const Eigen::Ref<const Eigen::VectorXd>& d, Eigen::Ref<Eigen::VectorXd> f) override;
  void project(Eigen::Ref<Eigen::VectorXd> f) const override;
  bool boxBounds(Eigen::Ref<Eigen::VectorXd> lo, Eigen::Ref<Eigen::VectorXd> hi) const override;

 private:
  double threshold_;
  Sides sides_;
  double lower_, upper_;  // admissible interval of λ, N
};

}  // namespace haystack::components
