#pragma once

#include <array>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "framework/base_force_field.h"
#include "framework/base_topology.h"
#include "framework/data.h"
#include "framework/link.h"

namespace haystack::components {

/// Which stiffness matrix K = ∂f/∂x the beams give the solvers.
enum class BeamTangent {
  kCorotated,  // material part Bᵀ K_r B only (as SOFA): symmetric, ignores the frame's motion
  kSymmetric,  // the symmetric part of the exact tangent (material and geometric stiffness)
  kExact,      // the full derivative of f along the solver's increments; not symmetric
};

}  // namespace haystack::components

namespace haystack {
template <>
struct EnumNames<components::BeamTangent> {
  static constexpr std::array<std::pair<std::string_view, components::BeamTangent>, 3> kValues{
      {{"corotated", components::BeamTangent::kCorotated},
       {"symmetric", components::BeamTangent::kSymmetric},
       {"exact", components::BeamTangent::kExact}}};
};
}  // namespace haystack

namespace haystack::components {

using Mat12 = Eigen::Matrix<double, 12, 12>;

/// Shear coefficient κ of a circular tube of outer radius r and inner radius rᵢ = ratio·r
/// (Cowper 1966, J. Appl. Mech. 33:335): with m = rᵢ/r,
///   κ = 6(1+ν)(1+m²)² / ((7+6ν)(1+m²)² + (20+12ν)m²),
/// 6(1+ν)/(7+6ν) for a solid circle (m = 0) and 2(1+ν)/(4+3ν) for a thin-walled tube (m → 1).
double circularShearCoefficient(double poisson_ratio, double ratio);

/// The linear Timoshenko beam stiffness (12x12, SI units) in the element frame, x along the beam:
/// DoFs (u_a, θ_a, u_b, θ_b), each (x, y, z). E in Pa, G in Pa, area A in m², bending moment of
/// area I (= I_y = I_z) in m⁴, torsion constant J in m⁴, shear coefficient κ, length L in m.
/// Bending carries the shear factor Φ = 12EI/(κGAL²) (Przemieniecki's element, exact for end
/// loads).
Mat12 timoshenkoBeamStiffness(double young_modulus, double shear_modulus, double area,
                              double moment_of_area, double torsion_constant, double kappa,
                              double length);

/// Timoshenko beams on the edges of a topology between Rigid3d frames (SOFA's BeamFEMForceField;
/// paper Eq. 8), solid or hollow circular sections, with a corotational frame per element.
///
/// Element (a, b). Each node's orientation R_i is first composed with a constant offset
/// Q_i = R0_iᵀ E0 from the rest state (R0_i the rest orientations, E0 the rest element frame:
/// x along the rest chord, y and z from node a's rest frame turned minimally to put its x on the
/// chord), so R̃_i = R_i Q_i coincide with the element frame at rest; the nodes' frames need not
/// point along the beam. Current deformation, 6 measures in the element frame:
///   φ = log(R̃_aᵀ R̃_b)                relative rotation: twist (x) and bending (y, z);
///   E = R̃_a exp(φ/2)                 the element frame: the mean of the two end frames
///                                       (so the two ends rotate by ∓φ/2 relative to it);
///   u = Eᵀ (x_b − x_a) − L0 e_x       elongation (x) and shear offsets (y, z).
/// The local Timoshenko matrix K_l (timoshenkoBeamStiffness) applied to the local displacements
/// (0, −φ/2, u, φ/2), which differ from the nodes' by a rigid motion only, gives the energy
/// W = ½ [u; φ]ᵀ K_r [u; φ], K_r = diag(EA/L, 12EI/(L³(1+Φ)) ×2, GJ/L, EI/L ×2). Forces and
/// torques are the exact gradient −∂W/∂x (torques conjugate to world-frame rotation increments
/// x ← exp(δω) x, the way the solvers integrate Rigid3d), so a rigid motion gives no force, and
/// a pure end moment or end torque gives exact constant curvature or twist for any mesh.
///
/// Section: area A = π(r² − rᵢ²), I = π(r⁴ − rᵢ⁴)/4, J = 2I, shear coefficient κ from
/// circularShearCoefficient. G = E / (2(1+ν)).
///
/// The stiffness given to the solvers (addDForce, addToMatrix) is evaluated at the positions of
/// the first product after the last addForce(); see BeamTangent. The default, corotated, is
/// symmetric positive semi-definite (so M − h²K stays positive definite for CG) and survives long
/// steps under sudden loads; symmetric and exact add the geometric stiffness (Newton converges
/// quadratically with exact, e.g. for quasi-static solves) and make a one-linearisation step
/// less robust far from equilibrium. The exact tangent differs from its symmetric part by ½[τ]×
/// on each node's rotation block (τ the net torque the beams put on the node), which vanishes at
/// nodes in equilibrium without an applied torque; SparseLDLSolver reads only the upper
/// triangle, so do not give it exact.
class BeamFEMForceField : public BaseForceField {
 public:
  BeamFEMForceField();
  void init() override;
  /// State: the element tangents (evaluated at the positions of the first product after the
  /// last addForce(), so not a function of the current positions) and whether they are due.
  void saveState(StateArchive& out) const override;
  void restoreState(const StateArchive& in) override;

  void addForce() override;
  void addDForce(double kFactor, double bFactor) override;
  void addToMatrix(MatrixAccumulator& matrix, double kFactor, double bFactor) override;
  double potentialEnergy() const override;
  std::vector<BaseMechanicalState*> states() const override { return {mstate_.get()}; }

  Index numElements() const { return static_cast<Index>(elements_.size()); }
  /// The nodes of element e.
  Edge elementNodes(Index e) const { return {elements_[e].a, elements_[e].b}; }
  /// Rest length of element e, m.
  double restLength(Index e) const { return elements_[e].length; }
  /// Section: area (m²), bending moment of area (m⁴), torsion constant (m⁴), shear coefficient.
  double area() const { return area_; }
  double momentOfArea() const { return moment_of_area_; }
  double torsionConstant() const { return 2 * moment_of_area_; }
  double shearCoefficient() const { return kappa_; }
  /// The local Timoshenko stiffness of element e (12x12, element frame), N/m, N, N·m.
  Mat12 localStiffness(Index e) const;

 private:
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  struct Element {
    Index a = 0, b = 0;
    double length = 0;        // L0, m
    Quat offset_a, offset_b;  // Q_a, Q_b: node frame to element frame, at rest
    Mat6 k_reduced;           // K_r, for (u, φ)
  };
  /// What an element's force and tangent need at a configuration.
  struct Local;

  Local evaluate(const Element& e) const;
  /// The element tangent ∂f/∂x (12x12, world), in the requested form.
  Mat12 tangent(const Element& e, const Local& s) const;
  /// Recomputes the element tangents if positions may have changed since.
  void updateTangents();

  Data<double> radius_;
  Data<double> radius_inner_;
  Data<double> young_modulus_;
  Data<double> poisson_ratio_;
  Data<BeamTangent> tangent_;
  Link<MechanicalState<Rigid3Types>> mstate_;
  Link<BaseTopology> topology_;

  double area_ = 0, moment_of_area_ = 0, kappa_ = 0, shear_modulus_ = 0;
  std::vector<Element> elements_;
  std::vector<Mat12> tangents_;  // per element, valid while !tangents_dirty_
  bool tangents_dirty_ = true;
};

}  // namespace haystack::components
