#pragma once

#include <memory>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Sparse>

#include "framework/base_mechanical_state.h"
#include "framework/constraint_resolution.h"

namespace haystack {

/// Jacobian rows of the constraints on one state: rows x numDofs() of the state, row-major.
using ConstraintJacobian = Eigen::SparseMatrix<double, Eigen::RowMajor>;

/// The constraint rows of one step, gathered from every constraint component at the free-motion
/// positions: the Jacobian H per state, the free violations, the law of each block of rows and
/// an initial guess of the forces (the constraint's own warm start).
class ConstraintSet {
 public:
  /// Appends a block of law->size() rows; returns the index of its first row.
  Index addBlock(std::unique_ptr<ConstraintResolution> law);
  /// H(row, dof) += value, dof an index into the state's flat deriv vector.
  void add(Index row, BaseMechanicalState* state, Index dof, double value);
  /// H(row, 3-vector block of node) += direction (Vec3 states, or the translation or rotation
  /// part of a Rigid3d node with `first` = 0 or 3).
  void addVec3(Index row, BaseMechanicalState* state, Index node, const Vec3& direction,
               int first = 0);
  void setViolation(Index row, double d) { violations_[row] = d; }
  /// All violations at once (numRows()), e.g. for a second solve from corrected positions.
  void replaceViolations(const Eigen::VectorXd& d) { violations_ = d; }
  void setInitialGuess(Index row, double lambda) { initial_[row] = lambda; }

  Index numRows() const { return static_cast<Index>(violations_.size()); }
  /// The states that rows act on, in the order they were first used.
  const std::vector<BaseMechanicalState*>& states() const { return states_; }
  /// H restricted to one state (numRows() x numDofs()).
  ConstraintJacobian jacobian(const BaseMechanicalState* state) const;
  const Eigen::VectorXd& violations() const { return violations_; }
  const Eigen::VectorXd& initialGuess() const { return initial_; }
  const std::vector<std::unique_ptr<ConstraintResolution>>& blocks() const { return blocks_; }
  /// First row of each block.
  const std::vector<Index>& blockRows() const { return block_rows_; }
  void clear();

 private:
  std::vector<std::unique_ptr<ConstraintResolution>> blocks_;
  std::vector<Index> block_rows_;
  Eigen::VectorXd violations_, initial_;
  std::vector<BaseMechanicalState*> states_;
  std::unordered_map<const BaseMechanicalState*, std::vector<Eigen::Triplet<double>>> entries_;
};

}  // namespace haystack
