#pragma once

#include <Eigen/Core>

#include "components/constraintsolver/projected_gauss_seidel.h"

namespace haystack::components {

/// How an active-set refinement ended.
struct ActiveSetResult {
  /// Active-set iterations (linear solves) made.
  int iterations = 0;
  /// Whether the active set stopped changing: lambda then solves the box rows' laws to round-off
  /// (with the other blocks' forces held).
  bool exact = false;
  /// Rows solved for: those of box laws and of Coulomb contacts.
  Eigen::Index solved_rows = 0;
};

/// Finishes a projected Gauss-Seidel solve exactly where Gauss-Seidel is slow. The rows of box
/// laws (bilateral rows, thresholds, frictionless contacts) are the optimality conditions of
/// min ½ λᵀWλ + λᵀd_free over lo ≤ λ ≤ hi, which a primal-dual active-set method (Hintermüller,
/// Ito and Kunisch 2002, a semismooth Newton method) solves in a few linear solves from a good
/// guess, however nearly redundant the rows are: each iteration takes the rows whose local update
/// λ_i − d_i / W_ii would leave [lo_i, hi_i] as held at that bound, solves for the others so
/// that their violations vanish, and stops when the partition repeats.
///
/// Coulomb contacts (ConstraintResolution::coulombContact) join in one of three states: apart
/// (no force), sticking (normal and tangents solved for, the normal possibly held at its cap) or
/// sliding along a direction t̂ (the force λ_n [1, μ t̂], λ_n solved for its gap). After each
/// solve a sticking contact whose tangential force leaves its disc slides along that force; a
/// sliding one whose slip runs along its force sticks, otherwise t̂ turns against the slip
/// (−d_t / |d_t|); the iterations stop when no state and no t̂ changes any more. Gauss-Seidel
/// alone cycles on a contact at the edge of its cone, sliding in one sweep and sticking in the
/// next. The linear solves are dense (LDLᵀ, or LU once a sliding contact makes them
/// unsymmetric), with 1e-12 of W's largest diagonal entry added against exact redundancy; blocks
/// of other laws keep their forces.
///
/// lambda (n, N): in, the current forces (a few Gauss-Seidel sweeps' worth); out, the refined
/// ones when the partition settled within max_iterations, else unchanged.
ActiveSetResult refineActiveSet(const ConstraintProblemView& problem, Eigen::VectorXd& lambda,
                                int max_iterations = 50);

}  // namespace haystack::components
