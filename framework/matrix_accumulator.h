#pragma once

#include <unordered_map>
#include <vector>

#include <Eigen/Sparse>

#include "framework/base_mechanical_state.h"

namespace haystack {

/// Where force fields and masses add their matrix contributions, in the global numbering of the
/// solver's degrees of freedom.
class MatrixAccumulator {
 public:
  virtual ~MatrixAccumulator() = default;
  /// First global row of `state`'s degrees of freedom, or -1 if it is not in this system.
  virtual long offset(const BaseMechanicalState* state) const = 0;
  virtual void add(Index row, Index col, double value) = 0;
  /// Adds a 3x3 block at (row, col).
  virtual void add(Index row, Index col, const Mat3& block) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) add(row + i, col + j, block(i, j));
  }
};

/// A MatrixAccumulator that collects triplets and builds an Eigen sparse matrix.
class TripletAccumulator : public MatrixAccumulator {
 public:
  explicit TripletAccumulator(std::unordered_map<const BaseMechanicalState*, Index> offsets)
      : offsets_(std::move(offsets)) {}
  long offset(const BaseMechanicalState* state) const override {
    auto it = offsets_.find(state);
    return it == offsets_.end() ? -1 : static_cast<long>(it->second);
  }
  void add(Index row, Index col, double value) override { triplets_.emplace_back(row, col, value); }
  using MatrixAccumulator::add;
  void build(Eigen::SparseMatrix<double>& out, Index size) const {
    out.resize(size, size);
    out.setFromTriplets(triplets_.begin(), triplets_.end());
  }
  void reserve(std::size_t n) { triplets_.reserve(n); }

 private:
  std::unordered_map<const BaseMechanicalState*, Index> offsets_;
  std::vector<Eigen::Triplet<double>> triplets_;
};

}  // namespace haystack
