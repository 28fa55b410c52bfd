#pragma once

#include <algorithm>
#include <unordered_map>
#include <utility>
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

namespace haystack {

/// A MatrixAccumulator that remembers the sparsity pattern of the previous assembly and writes
/// straight into its values (a binary search per column of each 3x3 block), so that assembling
/// the same structure again costs a fraction of building from triplets. It also remembers where
/// each add() of the last complete assembly went: an assembly that makes the same calls in the
/// same order (the same components on the same mesh) writes to those places with no search. An
/// entry outside the pattern switches that assembly back to triplets and makes a new pattern. The
/// first pattern can also be made by a pass that only records where entries go (beginPattern(), the
/// same adds, buildPattern()): far less memory than triplets of every value for a large mesh.
class PatternCachedAccumulator : public MatrixAccumulator {
 public:
  /// Whether a size x size pattern is kept.
  bool hasPattern(Index size) const {
    return has_pattern_ && matrix_.rows() == static_cast<Eigen::Index>(size);
  }
  /// Starts a pass that records the positions of the entries only (values are ignored).
  void beginPattern(const std::unordered_map<const BaseMechanicalState*, Index>* offsets,
                    Index size) {
    offsets_ = offsets;
    size_ = size;
    recording_ = true;
    blocks_.clear();
    scalars_.clear();
  }
  /// Ends the recording pass: the pattern (values 0) that the next begin() writes into.
  void buildPattern() {
    recording_ = false;
    auto sorted_unique = [](std::vector<std::pair<int, int>>& v) {  // (col, row)
      std::sort(v.begin(), v.end());
      v.erase(std::unique(v.begin(), v.end()), v.end());
    };
    sorted_unique(blocks_);
    sorted_unique(scalars_);
    const auto n = static_cast<std::size_t>(size_);
    std::vector<std::vector<int>> columns(n);
    for (const auto& [col, row] : blocks_)
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) columns[static_cast<std::size_t>(col + j)].push_back(row + i);
    for (const auto& [col, row] : scalars_) columns[static_cast<std::size_t>(col)].push_back(row);
    std::size_t nnz = 0;
    for (auto& c : columns) {
      std::sort(c.begin(), c.end());
      c.erase(std::unique(c.begin(), c.end()), c.end());
      nnz += c.size();
    }
    matrix_.resize(size_, size_);
    matrix_.makeCompressed();
    matrix_.resizeNonZeros(static_cast<Eigen::Index>(nnz));
    int* outer = matrix_.outerIndexPtr();
    int* inner = matrix_.innerIndexPtr();
    outer[0] = 0;
    for (std::size_t c = 0; c < n; ++c) {
      std::copy(columns[c].begin(), columns[c].end(), inner + outer[c]);
      outer[c + 1] = outer[c] + static_cast<int>(columns[c].size());
    }
    std::fill(matrix_.valuePtr(), matrix_.valuePtr() + nnz, 0.0);
    blocks_ = {};
    scalars_ = {};
    replay_.clear();  // its slots were the old pattern's
    has_pattern_ = true;
    ++pattern_builds_;
  }
  /// Starts an assembly of a size x size matrix.
  void begin(const std::unordered_map<const BaseMechanicalState*, Index>* offsets, Index size) {
    offsets_ = offsets;
    if (matrix_.rows() != static_cast<Eigen::Index>(size)) {
      matrix_.resize(0, 0);
      has_pattern_ = false;
      replay_.clear();
    }
    size_ = size;
    use_pattern_ = has_pattern_;
    triplets_.clear();
    cursor_ = 0;
    replaying_ = use_pattern_ && !replay_.empty();
    if (!replaying_) next_.clear();
    if (use_pattern_) std::fill(matrix_.valuePtr(), matrix_.valuePtr() + matrix_.nonZeros(), 0.0);
  }
  long offset(const BaseMechanicalState* state) const override {
    auto it = offsets_->find(state);
    return it == offsets_->end() ? -1 : static_cast<long>(it->second);
  }
  void add(Index row, Index col, double value) override {
    if (recording_) {
      scalars_.emplace_back(static_cast<int>(col), static_cast<int>(row));
      return;
    }
    if (use_pattern_) {
      if (replayed(row, col, false)) {
        matrix_.valuePtr()[replay_[cursor_++].slot[0]] += value;
        return;
      }
      if (double* slot = find(row, col)) {
        *slot += value;
        next_.push_back({static_cast<int>(row),
                         static_cast<int>(col),
                         false,
                         {static_cast<int>(slot - matrix_.valuePtr()), 0, 0}});
        return;
      }
      leavePattern();
    }
    triplets_.emplace_back(row, col, value);
  }
  void add(Index row, Index col, const Mat3& block) override {
    if (recording_) {
      blocks_.emplace_back(static_cast<int>(col), static_cast<int>(row));
      return;
    }
    if (use_pattern_ && replayed(row, col, true)) {
      double* values = matrix_.valuePtr();
      const Replay& r = replay_[cursor_++];
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) values[r.slot[j] + i] += block(i, j);
      return;
    }
    if (use_pattern_) {
      double* slots[9];
      bool found = true;
      for (int j = 0; j < 3 && found; ++j) {
        double* first = find(row, col + j);
        const int* inner = matrix_.innerIndexPtr();
        if (!first) {
          found = false;
          break;
        }
        const long p = first - matrix_.valuePtr();
        const long end = matrix_.outerIndexPtr()[col + j + 1];
        for (int i = 0; i < 3; ++i) {
          if (p + i < end && inner[p + i] == static_cast<int>(row + i)) {
            slots[3 * j + i] = matrix_.valuePtr() + p + i;
          } else {
            found = false;
            break;
          }
        }
      }
      if (found) {
        for (int j = 0; j < 3; ++j)
          for (int i = 0; i < 3; ++i) *slots[3 * j + i] += block(i, j);
        const auto at = [&](int j) { return static_cast<int>(slots[3 * j] - matrix_.valuePtr()); };
        next_.push_back(
            {static_cast<int>(row), static_cast<int>(col), true, {at(0), at(1), at(2)}});
        return;
      }
      leavePattern();
    }
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) triplets_.emplace_back(row + i, col + j, block(i, j));
  }
  /// The assembled matrix (compressed, column-major). Valid until the next begin().
  const Eigen::SparseMatrix<double>& finish() {
    if (use_pattern_) {
      // The calls as recorded, all of them: the record stands; otherwise this assembly's is it.
      if (!(replaying_ && cursor_ == replay_.size())) {
        if (replaying_) next_.assign(replay_.begin(), replay_.begin() + static_cast<long>(cursor_));
        replay_ = std::move(next_);
        next_.clear();
      }
    } else {
      replay_.clear();
      next_.clear();
    }
    if (!use_pattern_) {
      matrix_.resize(size_, size_);
      matrix_.setFromTriplets(triplets_.begin(), triplets_.end());
      matrix_.makeCompressed();
      has_pattern_ = true;
      ++pattern_builds_;
    }
    return matrix_;
  }
  /// How many times a pattern was (re)built from triplets.
  int patternBuilds() const { return pattern_builds_; }

 private:
  double* find(Index row, Index col) {
    const int* outer = matrix_.outerIndexPtr();
    const int* inner = matrix_.innerIndexPtr();
    const int* first = inner + outer[col];
    const int* last = inner + outer[col + 1];
    const int* it = std::lower_bound(first, last, static_cast<int>(row));
    if (it == last || *it != static_cast<int>(row)) return nullptr;
    return matrix_.valuePtr() + (it - inner);
  }
  /// Where one add() of the last assembly went: the slot of the entry, or of each column's first
  /// row of a 3x3 block (its three rows follow in the column).
  struct Replay {
    int row, col;
    bool block;
    int slot[3];
  };
  /// Whether this add() is the recorded assembly's next one. On the first that is not, the
  /// calls replayed so far become the start of this assembly's record, and searching resumes.
  bool replayed(Index row, Index col, bool block) {
    if (!replaying_) return false;
    if (cursor_ < replay_.size()) {
      const Replay& r = replay_[cursor_];
      if (r.row == static_cast<int>(row) && r.col == static_cast<int>(col) && r.block == block)
        return true;
    }
    replaying_ = false;
    next_.assign(replay_.begin(), replay_.begin() + static_cast<long>(cursor_));
    return false;
  }
  /// An entry outside the pattern: keep what was added so far as triplets and go on with those.
  void leavePattern() {
    use_pattern_ = false;
    triplets_.reserve(static_cast<std::size_t>(matrix_.nonZeros()) + 1024);
    for (int c = 0; c < matrix_.outerSize(); ++c)
      for (Eigen::SparseMatrix<double>::InnerIterator it(matrix_, c); it; ++it)
        triplets_.emplace_back(it.row(), it.col(), it.value());
  }

  const std::unordered_map<const BaseMechanicalState*, Index>* offsets_ = nullptr;
  Eigen::SparseMatrix<double> matrix_;
  std::vector<Eigen::Triplet<double>> triplets_;
  Index size_ = 0;
  bool has_pattern_ = false;
  bool use_pattern_ = false;
  bool recording_ = false;
  std::vector<std::pair<int, int>> blocks_, scalars_;  // recorded (col, row) of 3x3 blocks, entries
  std::vector<Replay> replay_, next_;  // the last complete assembly's adds; this one's so far
  std::size_t cursor_ = 0;             // the next add() to match in replay_
  bool replaying_ = false;             // every add() so far matched replay_
  int pattern_builds_ = 0;
};

}  // namespace haystack
