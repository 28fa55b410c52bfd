#include "components/constraintsolver/constraint_laws.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

#include "framework/error.h"

namespace haystack::components {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// One row: the force that zeroes d (λ − d / w), clamped to [lower, upper]. A row that moves
/// nothing (w ≤ 0) keeps its force: no force would change its violation.
double clampedStep(double w, double d, double f, double lower, double upper) {
  const double unclamped = w > 0 ? f - d / w : f;
  return std::clamp(unclamped, lower, upper);
}

/// Minimiser x of ½ xᵀ T x + gᵀ x over the disc |x| ≤ r, T symmetric positive semi-definite
/// (2x2): the tangential step of a frictional contact, x the tangential force and T x + g the
/// tangential slip. Inside the disc the slip is zero (stick); on its boundary the minimiser is
/// x = −(T + κ I)⁻¹ g with κ > 0, i.e. slip T x + g = −κ x, opposite to the force (slide).
Eigen::Vector2d minimiseOnDisc(const Eigen::Matrix2d& t, const Eigen::Vector2d& g, double r) {
  if (r <= 0) return Eigen::Vector2d::Zero();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen;
  eigen.computeDirect(t);
  const Eigen::Vector2d w = eigen.eigenvalues().cwiseMax(0.0);
  const Eigen::Vector2d gq = eigen.eigenvectors().transpose() * g;  // g in T's eigenbasis

  // Stick: the unconstrained minimiser (the least-norm one if T is singular), if it exists.
  bool bounded = true;
  Eigen::Vector2d xq;
  for (int i = 0; i < 2; ++i) {
    if (w[i] > 0) {
      xq[i] = -gq[i] / w[i];
    } else if (gq[i] == 0) {
      xq[i] = 0;
    } else {
      bounded = false;  // a slip direction no force resists: unbounded below
    }
  }
  if (bounded && xq.norm() <= r) return eigen.eigenvectors() * xq;

  // Slide: |x(κ)| = r. ψ(κ) = 1/|x(κ)| − 1/r is increasing and concave on κ > 0 (Moré and
  // Sorensen's trust-region subproblem), negative at 0 and ≥ 0 at |g|/r since |x(κ)| ≤ |g|/κ.
  // Newton's method, safeguarded by bisection.
  double lo = 0, hi = g.norm() / r, kappa = hi;
  for (int iteration = 0; iteration < 100; ++iteration) {
    double s2 = 0, s3 = 0;
    for (int i = 0; i < 2; ++i) {
      const double inverse = 1 / (w[i] + kappa);
      s2 += gq[i] * gq[i] * inverse * inverse;
      s3 += gq[i] * gq[i] * inverse * inverse * inverse;
    }
    const double norm = std::sqrt(s2);
    const double psi = 1 / norm - 1 / r;
    if (psi < 0) {
      lo = kappa;
    } else {
      hi = kappa;
    }
    double next = kappa - psi * norm * norm * norm / s3;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const bool done = std::abs(next - kappa) <= 1e-15 * kappa;
    kappa = next;
    if (done) break;
  }
  for (int i = 0; i < 2; ++i) xq[i] = -gq[i] / (w[i] + kappa);
  return eigen.eigenvectors() * (xq * (r / xq.norm()));  // exactly on the circle
}

}  // namespace

UnilateralResolution::UnilateralResolution(double max_force)
    : ConstraintResolution(1), max_force_(max_force) {
  HAYSTACK_ASSERT(max_force >= 0, "the maximal force of a unilateral contact is ≥ 0");
}

void UnilateralResolution::resolve(const Eigen::Ref<const Eigen::MatrixXd>& w_block,
                                   const Eigen::Ref<const Eigen::VectorXd>& d,
                                   Eigen::Ref<Eigen::VectorXd> f) {
  f[0] = clampedStep(w_block(0, 0), d[0], f[0], 0.0, max_force_);
}

void UnilateralResolution::project(Eigen::Ref<Eigen::VectorXd> f) const {
  f[0] = std::clamp(f[0], 0.0, max_force_);
}

UnilateralWithFrictionResolution::UnilateralWithFrictionResolution(double mu, double max_force)
    : ConstraintResolution(3), mu_(mu), max_force_(max_force) {
  HAYSTACK_ASSERT(mu >= 0, "a friction coefficient is ≥ 0");
  HAYSTACK_ASSERT(max_force >= 0, "the maximal force of a unilateral contact is ≥ 0");
}

void UnilateralWithFrictionResolution::resolve(const Eigen::Ref<const Eigen::MatrixXd>& w_block,
                                               const Eigen::Ref<const Eigen::VectorXd>& d,
                                               Eigen::Ref<Eigen::VectorXd> f) {
  const double normal_before = f[0];
  const double normal = clampedStep(w_block(0, 0), d[0], normal_before, 0.0, max_force_);
  if (normal <= 0) {
    f.setZero();  // separated: no friction either
    return;
  }
  f[0] = normal;
  // The tangential slip once the normal force has changed, then the tangential step.
  const Eigen::Vector2d slip =
      d.segment<2>(1) + w_block.block<2, 1>(1, 0) * (normal - normal_before);
  const Eigen::Matrix2d w_tangent = w_block.block<2, 2>(1, 1);
  const Eigen::Vector2d tangent = f.segment<2>(1);
  f.segment<2>(1) = minimiseOnDisc(w_tangent, slip - w_tangent * tangent, mu_ * normal);
}

void UnilateralWithFrictionResolution::project(Eigen::Ref<Eigen::VectorXd> f) const {
  if (f[0] <= 0) {
    f.setZero();
    return;
  }
  f[0] = std::min(f[0], max_force_);
  const double radius = mu_ * f[0];
  const double tangent = f.segment<2>(1).norm();
  if (tangent > radius) f.segment<2>(1) *= radius / tangent;
}

BilateralResolution::BilateralResolution(int size) : ConstraintResolution(size) {}

void BilateralResolution::resolve(const Eigen::Ref<const Eigen::MatrixXd>& w_block,
                                  const Eigen::Ref<const Eigen::VectorXd>& d,
                                  Eigen::Ref<Eigen::VectorXd> f) {
  if (factored_w_.rows() != w_block.rows() || factored_w_ != w_block) {
    factored_w_ = w_block;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(factored_w_);
    const Eigen::VectorXd& values = eigen.eigenvalues();
    const double cutoff = 1e-12 * values.cwiseAbs().maxCoeff();
    Eigen::VectorXd inverse_values(values.size());
    rank_deficient_ = false;
    for (Eigen::Index i = 0; i < values.size(); ++i) {
      if (values[i] > cutoff) {
        inverse_values[i] = 1 / values[i];
      } else {
        inverse_values[i] = 0;
        rank_deficient_ = true;
      }
    }
    inverse_w_ =
        eigen.eigenvectors() * inverse_values.asDiagonal() * eigen.eigenvectors().transpose();
  }
  f.noalias() -= inverse_w_ * d;
}

ThresholdResolution::ThresholdResolution(double threshold, Sides sides)
    : ConstraintResolution(1),
      threshold_(threshold),
      sides_(sides),
      lower_(sides == Sides::kPositiveOnly ? 0.0 : -threshold),
      upper_(sides == Sides::kNegativeOnly ? 0.0 : threshold) {
  HAYSTACK_ASSERT(threshold >= 0, "a force threshold is ≥ 0");
}

void ThresholdResolution::resolve(const Eigen::Ref<const Eigen::MatrixXd>& w_block,
                                  const Eigen::Ref<const Eigen::VectorXd>& d,
                                  Eigen::Ref<Eigen::VectorXd> f) {
  f[0] = clampedStep(w_block(0, 0), d[0], f[0], lower_, upper_);
}

void ThresholdResolution::project(Eigen::Ref<Eigen::VectorXd> f) const {
  f[0] = std::clamp(f[0], lower_, upper_);
}

bool UnilateralResolution::boxBounds(Eigen::Ref<Eigen::VectorXd> lo,
                                     Eigen::Ref<Eigen::VectorXd> hi) const {
  lo[0] = 0;
  hi[0] = max_force_;
  return true;
}

bool UnilateralWithFrictionResolution::coulombContact(double& mu, double& max_normal) const {
  mu = mu_;
  max_normal = max_force_;
  return true;
}

bool BilateralResolution::boxBounds(Eigen::Ref<Eigen::VectorXd> lo,
                                    Eigen::Ref<Eigen::VectorXd> hi) const {
  lo.setConstant(-std::numeric_limits<double>::infinity());
  hi.setConstant(std::numeric_limits<double>::infinity());
  return true;
}

bool ThresholdResolution::boxBounds(Eigen::Ref<Eigen::VectorXd> lo,
                                    Eigen::Ref<Eigen::VectorXd> hi) const {
  lo[0] = lower_;
  hi[0] = upper_;
  return true;
}

}  // namespace haystack::components
