#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Sparse>

#include "framework/base_linear_solver.h"
#include "framework/data.h"

namespace haystack::components {

/// Sparse direct solver on SuiteSparse CHOLMOD (SOFA's SparseLDLSolver): the matrix is assembled,
/// its symbolic analysis (fill-reducing ordering, elimination tree) is kept while the sparsity
/// pattern stays the same, and the numeric factorisation is redone at each setSystem().
/// CHOLMOD chooses a supernodal LLᵀ for large matrices; if the matrix is not positive definite the
/// step is redone with a simplicial LDLᵀ, which accepts symmetric indefinite matrices without
/// zero pivots.
class SparseLDLSolver : public BaseLinearSolver {
 public:
  SparseLDLSolver();
  ~SparseLDLSolver() override;
  void init() override;
  void reset() override;
  void setSystem(const LinearSystem& system) override;
  bool solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) override;
  /// With A = Pᵀ L D Lᵀ P: J A⁻¹ Jᵀ = Yᵀ D⁻¹ Y, Y = L⁻¹ P Jᵀ by forward solves on all of J's
  /// rows at once (dense, blocked); A⁻¹ is never formed.
  bool addJMInvJt(const Eigen::SparseMatrix<double, Eigen::RowMajor>& j, double factor,
                  Eigen::MatrixXd& w) override;
  std::string lastSolveSummary() const override;

  /// How many symbolic analyses and numeric factorisations were made since init.
  int analysisCount() const { return analysis_count_; }
  int factorizationCount() const { return factorization_count_; }
  /// Non-zeros of the factor, and floating-point operations of the last factorisation.
  double factorNonZeros() const;
  double factorFlops() const;

 private:
  struct Cholmod;
  bool analyze();
  bool factorize();

  std::unique_ptr<Cholmod> cholmod_;
  Eigen::SparseMatrix<double> matrix_;              // the assembled system, both triangles
  std::vector<int> pattern_outer_, pattern_inner_;  // pattern of the last analysis
  bool ready_ = false;
  bool use_ldlt_ = false;
  int analysis_count_ = 0;
  int factorization_count_ = 0;
};

}  // namespace haystack::components
