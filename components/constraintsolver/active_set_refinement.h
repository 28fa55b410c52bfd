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
  /// Rows whose laws are boxes, or were taken as their local boxes, of all rows.
  Eigen::Index box_rows = 0;
};

/// Finishes a projected Gauss-Seidel solve exactly where Gauss-Seidel is slow: the rows of box
/// laws (bilateral rows, thresholds, frictionless contacts) are the optimality conditions of
/// min ½ λᵀWλ + λᵀd_free over lo ≤ λ ≤ hi, which a primal-dual active-set method (Hintermüller,
/// Ito and Kunisch 2002, a semismooth Newton method) solves in a few linear solves from a good
/// guess, however nearly redundant the rows are: each iteration takes the rows whose local update
/// λ_i − d_i / W_ii would leave [lo_i, hi_i] as held at that bound, solves W_FF λ_F = −d_F for the
/// others (dense LDLᵀ, with 1e-12 of W's largest diagonal entry added against exact
/// redundancy), and stops when the partition repeats. A block that is not a box but has a local
/// box at its current forces (ConstraintResolution::localBoxBounds: a frictional contact that
/// sticks) is solved as that box, then projected back onto its law; other blocks (a sliding
/// contact) keep their forces. The Gauss-Seidel sweeps that follow settle them.
///
/// lambda (n, N): in, the current forces (a few Gauss-Seidel sweeps' worth); out, the refined
/// ones when the partition settled within max_iterations, else unchanged.
ActiveSetResult refineActiveSet(const ConstraintProblemView& problem, Eigen::VectorXd& lambda,
                                int max_iterations = 30);

}  // namespace haystack::components
