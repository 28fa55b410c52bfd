#pragma once

#include <array>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "framework/base_force_field.h"
#include "framework/base_rotation_finder.h"
#include "framework/base_topology.h"
#include "framework/data.h"
#include "framework/link.h"

namespace haystack::components {

/// How an element's rotation is taken out of its motion.
enum class FemMethod {
  kSmall,  // linear elasticity, no rotation: fast, wrong under large rotations
  kLarge,  // corotational, rotation from the element's edges as SOFA does
  kPolar,  // corotational, SOFA's: polar rotation of the edges, polar(Ds) polar(Dm)ᵀ
  kSvd,    // as polar, and for an inverted or flat element a proper rotation from F's SVD
};

/// Which stiffness matrix K = ∂f/∂x the solvers get for corotational elements.
enum class FemTangent {
  kCorotated,  // R K0 Rᵀ: SOFA's choice, symmetric positive semi-definite, ignores dR/dx
  kExact,      // the full derivative, dR/dx included (what finite differences give)
};

}  // namespace haystack::components

namespace haystack {
template <>
struct EnumNames<components::FemMethod> {
  static constexpr std::array<std::pair<std::string_view, components::FemMethod>, 4> kValues{
      {{"small", components::FemMethod::kSmall},
       {"large", components::FemMethod::kLarge},
       {"polar", components::FemMethod::kPolar},
       {"svd", components::FemMethod::kSvd}}};
};
template <>
struct EnumNames<components::FemTangent> {
  static constexpr std::array<std::pair<std::string_view, components::FemTangent>, 2> kValues{
      {{"corotated", components::FemTangent::kCorotated},
       {"exact", components::FemTangent::kExact}}};
};
}  // namespace haystack

namespace haystack::components {

/// Isotropic linear elasticity matrix D (6x6) for strains (xx, yy, zz, xy, yz, zx) with
/// engineering shears, Pa.
Eigen::Matrix<double, 6, 6> isotropicElasticity(double young_modulus, double poisson_ratio);
/// Lamé's coefficients λ and μ (Pa) of an isotropic material: E ν / ((1 + ν)(1 − 2ν)) and
/// E / (2 (1 + ν)).
struct LameCoefficients {
  double lambda, mu;
};
LameCoefficients lameCoefficients(double young_modulus, double poisson_ratio);

/// Linear tetrahedra (P1) with linear or corotational elasticity (SOFA's
/// TetrahedronFEMForceField; paper Eq. 7): per element f = −R K0 (Rᵀ x − X), with K0 = V Bᵀ D B
/// from the rest shape X, and R the element's rotation (identity for method small).
/// Potential energy ½ dᵀ K0 d with d = Rᵀ x − X; f is its exact gradient for small only: SOFA's
/// rotations (large's edge frame; polar's and svd's P(Ds) P(Dm)ᵀ, the edges' polar factors, not
/// F's) leave a rotation term in ∂E/∂x, as in SOFA.
class TetrahedronFEMForceField : public BaseForceField, public BaseRotationFinder {
 public:
  TetrahedronFEMForceField();
  void init() override;
  /// State: the element rotations of the last addForce() (the stiffness of the next products).
  void saveState(StateArchive& out) const override;
  void restoreState(const StateArchive& in) override;

  /// After each step: elements turned inside out (their volume's sign against the rest shape's)
  /// are an error naming the first (method svd, made to recover from them: a warning, once).
  void onEndStep(double time, double dt) override;

  void addForce() override;
  void addDForce(double kFactor, double bFactor) override;
  void addToMatrix(MatrixAccumulator& matrix, double kFactor, double bFactor) override;
  double potentialEnergy() const override;
  std::vector<BaseMechanicalState*> states() const override { return {mstate_.get()}; }

  Index numElements() const { return static_cast<Index>(elements_.size()); }
  FemMethod method() const { return *method_; }
  /// The rest stiffness K0 of element e (12x12, N/m), in the rest frame.
  const Eigen::Matrix<double, 12, 12>& restStiffness(Index e) const { return elements_[e].k0; }
  /// The rotation of element e (rest to current) at the last addForce().
  const Mat3& rotation(Index e) const { return rotations_[e]; }

  /// Rotation finder: each node gets the rotation nearest to the mean of its elements'
  /// rotations (SOFA's choice), identity if it belongs to no element.
  const BaseMechanicalState* rotatedState() const override { return mstate_.get(); }
  void nodeRotations(std::vector<Mat3>& out) const override;

 private:
  struct Element {
    std::array<Index, 4> nodes;
    std::array<Vec3, 4> rest;          // X, m
    Mat3 rest_inverse;                 // [X1−X0, X2−X0, X3−X0]⁻¹, 1/m
    Mat3 rest_frame;                   // SOFA's edge frame of the rest shape (rows = axes)
    Mat3 rest_polar;                   // the polar rotation of [X1−X0, X2−X0, X3−X0]
    Eigen::Matrix<double, 12, 12> k0;  // rest stiffness, N/m (assembly; restStiffness())
    // K0 as the element loops apply it: K0 u = V Bᵀ D B u from the shape-function gradients
    // (1/m), the rest volume (m³) and Lamé's coefficients (Pa); 15 numbers read instead of 144.
    std::array<Vec3, 4> gradients;
    double volume = 0, lambda = 0, mu = 0;
  };

  /// K0 u (N) for nodal displacements u (m, rest frame): the same product as k0 * u.
  static Eigen::Matrix<double, 12, 1> restStiffnessTimes(const Element& e,
                                                         const Eigen::Matrix<double, 12, 1>& u);

  /// Rotation (rest to current) of an element at positions x.
  Mat3 computeRotation(const Element& e, const std::array<Vec3, 4>& x) const;
  /// Whether the svd method takes the element's rotation from F's SVD (SOFA's rule: det F below
  /// 1e-6, an inverted or flat element) rather than as polar does.
  bool svdBranch(const Element& e, const Mat3& ds) const {
    return *method_ == FemMethod::kSvd && (ds * e.rest_inverse).determinant() < 1e-6;
  }
  /// d(rotation) for a change dx of the element's nodes (exact tangent).
  Mat3 rotationDerivative(const Element& e, const std::array<Vec3, 4>& x, const Mat3& rotation,
                          const Eigen::Matrix<double, 12, 1>& dx) const;
  /// Element force change for dx with the exact tangent (N).
  Eigen::Matrix<double, 12, 1> exactDForce(const Element& e, const std::array<Vec3, 4>& x,
                                           const Mat3& rotation,
                                           const Eigen::Matrix<double, 12, 1>& dx) const;
  std::array<Vec3, 4> elementPositions(const Element& e) const;

  Data<std::vector<double>> young_modulus_;
  Data<double> poisson_ratio_;
  Data<FemMethod> method_;
  Data<FemTangent> tangent_;
  Data<bool> compute_global_matrix_;
  Link<MechanicalState<Vec3Types>> mstate_;
  Link<BaseTopology> topology_;

  std::vector<Element> elements_;
  std::vector<Mat3> rotations_;  // per element, updated by addForce()
  bool inversion_warned_ = false;
};

}  // namespace haystack::components
