#pragma once

#include <vector>

#include "framework/base_force_field.h"
#include "framework/base_mechanical_state.h"

namespace haystack::testing {

/// Results of checking a force field's derivatives at the current state by central finite
/// differences along a random direction (errors are relative to the size of the compared value).
struct DerivativeReport {
  double force_vs_energy = 0;    // f·d against −dE/dε
  double product_vs_fd = 0;      // K d (addDForce) against (f(x+εd) − f(x−εd)) / 2ε
  double matrix_vs_product = 0;  // K d from addToMatrix against addDForce
  double matrix_asymmetry = 0;   // |K − Kᵀ| / |K|
  double force_norm = 0;         // |f| at the state, to tell a trivial check from a real one
};

/// The reusable derivative harness (docs/conventions.md item 7): for any force field acting on
/// Vec3d or Rigid3d states, checks f = −∂E/∂x and K = ∂f/∂x by central differences along a
/// direction drawn from `seed`, with velocities set to zero (so only the elastic part is checked).
/// The states are restored afterwards. `check_energy` is false for forces without a potential.
DerivativeReport checkDerivatives(BaseForceField& force_field, unsigned seed, double epsilon,
                                  bool check_energy = true);

}  // namespace haystack::testing
