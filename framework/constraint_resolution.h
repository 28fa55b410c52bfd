#pragma once

#include <Eigen/Core>

namespace haystack {

/// The law of one block of consecutive constraint rows (SOFA's ConstraintResolution), applied
/// inside projected Gauss-Seidel.
///
/// Conventions: a row's violation d (m) is what the law wants to be 0 (bilateral) or >= 0
/// (unilateral gap); d = d_free + W λ with W = H A⁻¹ Hᵀ (m/N) symmetric positive semi-definite,
/// and a positive λ (N) pushes apart, i.e. increases d.
class ConstraintResolution {
 public:
  explicit ConstraintResolution(int size) : size_(size) {}
  virtual ~ConstraintResolution() = default;
  /// Rows of the block.
  int size() const { return size_; }
  /// Updates the block's forces f so that its law holds with the other blocks' forces fixed.
  /// `w_block` is the block's diagonal block of W, `d` its current violations (the effect of the
  /// current f included).
  virtual void resolve(const Eigen::Ref<const Eigen::MatrixXd>& w_block,
                       const Eigen::Ref<const Eigen::VectorXd>& d,
                       Eigen::Ref<Eigen::VectorXd> f) const = 0;

 private:
  int size_;
};

}  // namespace haystack
