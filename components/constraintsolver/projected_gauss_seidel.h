#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "components/constraintsolver/constraint_laws.h"

namespace haystack::components {

/// The constraint problem of one step, in the conventions of framework/constraint_resolution.h:
/// find λ such that every block's law holds for the violations d = d_free + W λ.
struct ConstraintProblem {
  /// Compliance in constraint space W = H A⁻¹ Hᵀ, (n x n), m/N, symmetric positive semi-definite.
  Eigen::MatrixXd W;
  /// Violations after the free motion (λ = 0), (n), m.
  Eigen::VectorXd d_free;
  /// The laws, covering the rows in order: block k holds the rows that follow those of blocks
  /// 0..k−1, and the sizes sum to n.
  std::vector<std::unique_ptr<ConstraintResolution>> blocks;
};

/// A problem whose parts live elsewhere (a step's ConstraintSet and the compliance built beside
/// it); what the functions below read. A ConstraintProblem converts to it.
struct ConstraintProblemView {
  const Eigen::MatrixXd& W;
  const Eigen::VectorXd& d_free;
  const std::vector<std::unique_ptr<ConstraintResolution>>& blocks;
  ConstraintProblemView(const Eigen::MatrixXd& w, const Eigen::VectorXd& d,
                        const std::vector<std::unique_ptr<ConstraintResolution>>& b)
      : W(w), d_free(d), blocks(b) {}
  ConstraintProblemView(const ConstraintProblem& p)  // NOLINT: implicit on purpose
      : W(p.W), d_free(p.d_free), blocks(p.blocks) {}
};

/// How a Gauss-Seidel solve ended.
struct GaussSeidelResult {
  /// Sweeps made, 0..max_iterations.
  int iterations = 0;
  /// Error of the last sweep, in m: Σ over blocks of the change of the violations that the
  /// block's new forces make through W_jj (SOFA's measure: Σ_l |W_ll Δλ_l| for a one-row block,
  /// Σ_l ‖(W_lm Δλ_m)_m‖₂ over the rows l of a larger block). Infinite if no sweep was made
  /// (max_iterations = 0), 0 for a problem without rows.
  double residual = 0;
  /// Whether residual < tolerance.
  bool converged = false;
};

/// Projected (block) Gauss-Seidel, SOFA's BlockGaussSeidelConstraintSolver: sweeps the blocks in
/// order; for block j, d_j = d_free_j + Σ_k W_jk λ_k with the latest forces, then the block's law
/// updates λ_j (ConstraintResolution::resolve). With sor ≠ 1 each block's update is relaxed,
/// λ_j ← λ_j + sor (λ_j^law − λ_j), and projected back onto the law's admissible forces; the next
/// blocks see the relaxed forces (classical SOR; SOFA instead blends the whole sweep afterwards).
/// Stops after the first sweep whose error (GaussSeidelResult::residual) is below tolerance, or
/// after max_iterations sweeps.
///
/// lambda (n, N): in, the warm start (e.g. the previous step's forces; zero for a cold start),
/// first projected onto each law's admissible forces; out, the solution. max_iterations ≥ 0.
/// tolerance in m, ≥ 0; SOFA's default scaleTolerance multiplies its tolerance by n, so pass
/// tolerance·n to match a SOFA scene. sor: relaxation factor, in (0, 2).
///
/// The violations are kept up to date incrementally (d += W_·j Δλ_j after each block whose forces
/// changed), so a sweep costs O(n · rows that changed) and reads W by columns only.
GaussSeidelResult solveProjectedGaussSeidel(const ConstraintProblemView& problem,
                                            Eigen::VectorXd& lambda, int max_iterations,
                                            double tolerance, double sor = 1.0);

/// The violations d = d_free + W λ, (n), m, for forces lambda (n, N).
Eigen::VectorXd computeViolations(const ConstraintProblemView& problem,
                                  const Eigen::VectorXd& lambda);

/// How far lambda (n, N) is from satisfying every law, in m: the largest component of
/// W_jj (λ_j^law − λ_j) over the blocks, where λ_j^law is one local solve of block j from the
/// violations of lambda (0 exactly at a solution). For a unilateral row this is |min(W_jj λ_j,
/// d_j)|, the natural complementarity residual with the force expressed as a displacement.
/// A row with W_jj = 0 moves nothing and counts as satisfied: check its violation directly.
double complementarityResidual(const ConstraintProblemView& problem, const Eigen::VectorXd& lambda);

}  // namespace haystack::components
