#pragma once

#include <string>

#include <Eigen/Core>
#include <Eigen/Sparse>

#include "framework/base_mechanical_state.h"
#include "framework/component.h"

namespace haystack {

/// A linear operator A (square, symmetric) given by an ODE solver: as a product, and assembled.
class LinearSystem {
 public:
  virtual ~LinearSystem() = default;
  virtual Index size() const = 0;
  /// y = A x
  virtual void multiply(const Eigen::VectorXd& x, Eigen::VectorXd& y) const = 0;
  /// The assembled matrix (both triangles stored).
  virtual void assemble(Eigen::SparseMatrix<double>& out) const = 0;
  /// Where the DoFs of `state` start in this operator's vectors, or -1 if it has none.
  virtual long stateOffset(const BaseMechanicalState* /*state*/) const { return -1; }
};

/// Solves A x = b for the operator last given to setSystem().
class BaseLinearSolver : public Component {
 public:
  /// Takes a new operator (a direct solver factorises it here).
  virtual void setSystem(const LinearSystem& system) = 0;
  /// A new operator arrived, but the caller (an iterative solver using this one as its
  /// preconditioner) keeps the current factorisation: only cheap updates belong here (a warped
  /// preconditioner follows the rotations). The default keeps everything as it is.
  virtual void followSystem(const LinearSystem& /*system*/) {}
  /// Solves with the current operator; may be called many times per setSystem().
  /// Returns false and reports an error if it could not.
  virtual bool solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) = 0;
  /// Solves for every column of b at once (x gets b's shape). The default solves column by
  /// column; a direct solver reads its factor once for all of them (blocked triangular solves),
  /// and an iterative one runs the columns' iterations side by side with such solves.
  virtual bool solveColumns(const Eigen::MatrixXd& b, Eigen::MatrixXd& x);
  /// Iterations and residual of the last solve, for logs and benchmarks.
  virtual std::string lastSolveSummary() const { return ""; }

  /// W += factor · J A⁻¹ Jᵀ for the current operator, J with few rows (constraint rows). The
  /// default solves once per row; a direct solver does sparse triangular solves instead.
  virtual bool addJMInvJt(const Eigen::SparseMatrix<double, Eigen::RowMajor>& j, double factor,
                          Eigen::MatrixXd& w);
  /// The solver whose A⁻¹ the constraint corrections use, both for W and for the corrective
  /// motion, so the two agree: itself, or for an iterative solver its preconditioner.
  virtual BaseLinearSolver* complianceSolver() { return this; }
};

}  // namespace haystack
