#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "framework/base_constraint.h"
#include "framework/base_force_field.h"
#include "framework/base_mapping.h"
#include "framework/base_mass.h"
#include "framework/base_mechanical_state.h"

// The derivative harness (docs/conventions.md item 7): every force field, mass, constraint and
// mapping is checked through one of the functions below, by central finite differences along
// directions drawn from a fixed seed. Each restores the states it moved and leaves the
// component's caches at the unperturbed state. Errors are relative to the size of the compared
// value unless said otherwise.
//
// Registry: a test that checks a component's derivatives is named `Derivatives_<key>` (any
// suite; a parameterised test's name may go on after a '/'), the key being the component's
// class and template with ',' made '_', e.g. `Derivatives_TetrahedronFEMForceField_Vec3d`.
// derivative_registry_test.cc fails when a registered force field, mass, constraint or mapping
// has no such test.

namespace haystack::testing {

/// Results of checking a force field's derivatives at the current positions.
struct DerivativeReport {
  double force_vs_energy = 0;    // f·d against −dE/dε (velocities zero)
  double product_vs_fd = 0;      // K d (addDForce(1, 0)) against (f(x+εd) − f(x−εd)) / 2ε
  double matrix_vs_product = 0;  // K d from addToMatrix(1, 0) against addDForce(1, 0)
  double matrix_asymmetry = 0;   // |K − Kᵀ| / |K|
  double force_norm = 0;         // |f| at the state, to tell a trivial check from a real one
  // The damping B = ∂f/∂v, at velocities drawn from the seed (|v| = 1 m/s over all DoFs):
  double damping_vs_fd = 0;  // B d (addDForce(0, 1)) against (f(v+εd) − f(v−εd)) / 2ε
  double damping_matrix_vs_product = 0;  // B d from addToMatrix(0, 1) against addDForce(0, 1)
  double damping_norm = 0;               // |B d|, to tell a field without damping
};

/// Checks f = −∂E/∂x and K = ∂f/∂x at zero velocity, and B = ∂f/∂v at random velocities, for a
/// force field on Vec3d or Rigid3d states (Rigid3d positions moved as the solver moves them,
/// x ⊕ ε d with world rotation vectors). `check_energy` is false for forces without a
/// potential.
DerivativeReport checkDerivatives(BaseForceField& force_field, unsigned seed, double epsilon,
                                  bool check_energy = true);

/// Results of checking a mass (errors relative, except `smallest_eigenvalue`).
struct MassReport {
  double matrix_vs_product = 0;    // M d from addToMatrix against addMDx
  double matrix_asymmetry = 0;     // |M − Mᵀ| / |M|
  double smallest_eigenvalue = 0;  // of M, in kg or kg·m² (> 0: positive definite)
  double kinetic_vs_matrix = 0;    // kineticEnergy() against ½ vᵀ M v
  double gravity_vs_matrix = 0;    // addGravityForce(g) against M [g; 0] per node
  double total_vs_matrix = 0;      // totalMass() against eₓᵀ M eₓ (eₓ: 1 on each node's x)
  double total_mass = 0;           // kg
};

/// Checks that a mass's matrix, its product, its kinetic energy, its weight and its total
/// agree. The mass is linear in the state: no finite differences, exact identities.
MassReport checkMass(BaseMass& mass, unsigned seed);

/// Results of checking a mapping to a Vec3d state.
struct MappingReport {
  double product_vs_fd = 0;  // J d (applyJ) against (out(x ⊕ εd) − out(x ⊕ −εd)) / 2ε
  double matrix_vs_product = 0;    // getJ · d against applyJ
  double transpose_vs_matrix = 0;  // applyJT(w) against Jᵀ w (kForce and kDf, worst)
  double adjoint = 0;              // |⟨J d, w⟩ − ⟨d, Jᵀ w⟩| / (|J d| |w|)
  double velocity_vs_product = 0;  // apply()'s output velocity against J v_in
  double jd_norm = 0;              // |J d|
};

/// Checks a mapping's Jacobian against finite differences of apply(), and J, Jᵀ, getJ and the
/// mapped velocity against each other.
MappingReport checkMapping(BaseMapping& mapping, unsigned seed, double epsilon);

/// Expects checkMapping at seeds 1..3 to find J within `fd_tolerance` of the finite differences
/// and J, Jᵀ, getJ and the mapped velocity agreeing to rounding (gtest failures otherwise).
void expectMappingDerivatives(BaseMapping& mapping, double fd_tolerance);

/// How checkConstraint perturbs the states its rows act on.
struct ConstraintCheckOptions {
  /// One direction per DoF that some row touches (2 builds each), or one random direction
  /// drawn from `seed` over all of them.
  bool each_touched_dof = false;
  /// Leave the rotation DoFs of Rigid3d states alone (for rows that hold the directions of a
  /// frame fixed, which then have no rotational entries).
  bool translations_only = false;
  unsigned seed = 1;
  double epsilon = 1e-7;  // m (and rad)
};

/// Results of checking a constraint's Jacobian H = ∂d/∂x.
struct ConstraintReport {
  Index rows = 0;              // rows built at the state
  bool same_rows = true;       // every perturbed build gave the same blocks
  Eigen::VectorXd error;       // per row, max over directions of |Δd/Δε − H dir| (m per m)
  Eigen::VectorXd violations;  // per row, at the state, m
  Index directions = 0;        // directions tried
  double jacobian_norm = 0;    // |H| (Frobenius), to tell a trivial check from a real one
  /// max of `error` over `rows_checked` (all rows when empty).
  double worst(const std::vector<Index>& rows_checked = {}) const;
};

/// Checks the rows a constraint builds at the current positions against finite differences of
/// their violations. The constraint's internal state must not change between builds (it
/// changes when it is told the forces, which this does not do).
ConstraintReport checkConstraint(BaseConstraint& constraint, const ConstraintCheckOptions& options);

/// The registry key of a component class and template: "RigidMapping_Rigid3d_Vec3d".
std::string derivativeTestKey(const std::string& class_name, const std::string& template_name);

}  // namespace haystack::testing
