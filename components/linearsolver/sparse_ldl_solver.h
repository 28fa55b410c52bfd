#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Sparse>

#include "framework/base_linear_solver.h"
#include "framework/data.h"

namespace haystack::components {

/// Sparse direct solver on SuiteSparse CHOLMOD (SOFA's SparseLDLSolver): the matrix is assembled,
/// its symbolic analysis (fill-reducing ordering: AMD's or METIS's, whichever gives the smaller
/// factor; elimination tree) is kept while the sparsity pattern stays the same, and the numeric
/// factorisation is redone at each setSystem() whose matrix differs from the factor's (a linear
/// body's system, the same bits at every step while its fixed DoFs and dt stay, is factorised
/// once).
/// CHOLMOD chooses a supernodal LLᵀ for large matrices; if the matrix is not positive definite the
/// step is redone with a simplicial LDLᵀ, which accepts symmetric indefinite matrices without
/// zero pivots.
///
/// State: the numeric factor in use (an iterative solver may keep one for many steps), whether
/// it is usable, the LDLᵀ switch, the factorisation count. A numeric factor is never modified
/// once another owner shares it: saveState() shares it with the archive (no copy: the liver's
/// factor holds ~2.7 M non-zeros), and the next factorisation then goes into a new factor made
/// from the symbolic analysis (a copy of a symbolic factor: no values); an unshared factor is
/// refactorised in place, with the same bits. Instances restored from one state share its
/// factor, read-only (CHOLMOD's solves do not modify it).
/// Cache: the symbolic analysis (ordering, elimination tree, supernodes), kept across restores
/// and reset() while the sparsity pattern and the LL/LDL choice stay the same; a restored state
/// brings its own, equivalent one when it has a factor (the same pattern gives the same
/// ordering), so a restore never re-analyses.
class SparseLDLSolver : public BaseLinearSolver {
 public:
  SparseLDLSolver();
  ~SparseLDLSolver() override;
  void init() override;
  void saveState(StateArchive& out) const override;
  void restoreState(const StateArchive& in) override;
  void setSystem(const LinearSystem& system) override;
  bool solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) override;
  /// All the columns in one CHOLMOD solve (supernodal: BLAS level 3 on the factor, read once).
  bool solveColumns(const Eigen::MatrixXd& b, Eigen::MatrixXd& x) override;
  /// With A = Pᵀ L D Lᵀ P: J A⁻¹ Jᵀ = Yᵀ D⁻¹ Y, Y = L⁻¹ P Jᵀ by forward solves on all of J's
  /// rows at once; A⁻¹ is never formed. A supernodal factor visits only the supernodes J's
  /// columns reach in the elimination tree (Y is zero elsewhere); a simplicial one solves dense.
  bool addJMInvJt(const Eigen::SparseMatrix<double, Eigen::RowMajor>& j, double factor,
                  Eigen::MatrixXd& w) override;
  std::string lastSolveSummary() const override;

  /// How many symbolic analyses this instance made since it was created (a cache's count: not
  /// restored), and how many numeric factorisations the run made since init (state).
  int analysisCount() const { return analysis_count_; }
  int factorizationCount() const { return factorization_count_; }
  /// How many setSystem() calls since init kept the factor: the matrix was the factor's, bit for
  /// bit (state).
  int reuseCount() const { return reused_count_; }
  /// Whether the factor is supernodal (CHOLMOD's choice for large matrices).
  bool supernodal() const;
  /// Whether a numeric factor is held (false after init, before the first system).
  bool hasFactor() const { return factor_ != nullptr; }
  /// Bytes of the numeric factor's values and indices (0 without one).
  std::size_t factorBytes() const;
  /// Non-zeros of the factor, and floating-point operations of the last factorisation.
  double factorNonZeros() const;
  double factorFlops() const;

 private:
  struct Cholmod;
  struct Factor;
  struct Analysis;
  bool analyze();
  bool factorize();
  /// addJMInvJt() by a forward solve restricted to the supernodes that J's non-zero columns
  /// reach in the elimination tree (a supernodal LLᵀ factor only).
  bool addJMInvJtSparse(const Eigen::SparseMatrix<double, Eigen::RowMajor>& j, double factor,
                        Eigen::MatrixXd& w);

  std::unique_ptr<Cholmod> cholmod_;          // this instance's CHOLMOD workspace
  std::shared_ptr<const Analysis> analysis_;  // cache: symbolic analysis of the last pattern
  std::shared_ptr<Factor> factor_;            // state: numeric factor (immutable while shared)
  Eigen::SparseMatrix<double> matrix_;        // scratch: the assembled system, both triangles
  bool ready_ = false;
  bool use_ldlt_ = false;
  int analysis_count_ = 0;
  int factorization_count_ = 0;
  int reused_count_ = 0;  // setSystem() calls that kept the factor (the same matrix)
  // Scratch and statistics of the sparse forward solves: Y, the supernodes reached, the factor
  // entries they hold against the whole factor's, summed over calls.
  Eigen::MatrixXd y_;
  std::vector<char> reached_;
  double reached_entries_ = 0, offered_entries_ = 0;
};

}  // namespace haystack::components
