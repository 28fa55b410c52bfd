#include "components/constraintsolver/active_set_refinement.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Cholesky>

namespace haystack::components {

ActiveSetResult refineActiveSet(const ConstraintProblemView& problem, Eigen::VectorXd& lambda,
                                int max_iterations) {
  const Eigen::Index n = problem.d_free.size();
  ActiveSetResult result;
  Eigen::VectorXd lo = Eigen::VectorXd::Constant(n, -std::numeric_limits<double>::infinity());
  Eigen::VectorXd hi = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  std::vector<char> box(static_cast<std::size_t>(n), 0);
  Eigen::Index row = 0;
  for (const auto& block : problem.blocks) {
    const int size = block->size();
    if (block->boxBounds(lo.segment(row, size), hi.segment(row, size)) ||
        block->localBoxBounds(lambda.segment(row, size), lo.segment(row, size),
                              hi.segment(row, size)))
      for (int r = 0; r < size; ++r)
        box[static_cast<std::size_t>(row + r)] = problem.W(row + r, row + r) > 0;
    row += size;
  }
  for (Eigen::Index i = 0; i < n; ++i) result.box_rows += box[static_cast<std::size_t>(i)];
  if (result.box_rows == 0) return result;

  // The partition: -1 held at lo, +1 held at hi, 0 free (solved for); non-box rows are held at
  // their current forces.
  Eigen::VectorXd trial = lambda;
  Eigen::VectorXd d = problem.d_free + problem.W * trial;
  // Hysteresis of kSlack (N) at the bounds: a row solved to round-off on its bound would otherwise
  // flip between held and free from one iteration to the next.
  constexpr double kSlack = 1e-10;
  auto classify = [&](const Eigen::VectorXd& forces, const Eigen::VectorXd& violations,
                      const std::vector<int>& previous) {
    std::vector<int> state(static_cast<std::size_t>(n), 0);
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (!box[k]) continue;
      const double local = forces[i] - violations[i] / problem.W(i, i);
      const double slack = previous[k] == 0 ? kSlack : -kSlack;
      state[k] = local < lo[i] - slack ? -1 : local > hi[i] + slack ? 1 : 0;
      if (previous[k] != 0 && state[k] != 0) state[k] = local < 0.5 * (lo[i] + hi[i]) ? -1 : 1;
    }
    return state;
  };
  std::vector<int> state = classify(trial, d, std::vector<int>(static_cast<std::size_t>(n), 0));
  const double shift = 1e-12 * problem.W.diagonal().maxCoeff();
  std::vector<Eigen::Index> free;
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    result.iterations = iteration + 1;
    free.clear();
    for (Eigen::Index i = 0; i < n; ++i) {
      const int s = state[static_cast<std::size_t>(i)];
      if (!box[static_cast<std::size_t>(i)]) continue;
      if (s == 0) {
        free.push_back(i);
        trial[i] = 0;
      } else {
        trial[i] = s < 0 ? lo[i] : hi[i];
      }
    }
    const auto m = static_cast<Eigen::Index>(free.size());
    if (m > 0) {
      d = problem.d_free + problem.W * trial;
      Eigen::MatrixXd w_ff(m, m);
      Eigen::VectorXd rhs(m);
      for (Eigen::Index a = 0; a < m; ++a) {
        rhs[a] = -d[free[a]];
        for (Eigen::Index b = 0; b < m; ++b) w_ff(a, b) = problem.W(free[a], free[b]);
        w_ff(a, a) += shift;
      }
      const Eigen::VectorXd solved = w_ff.ldlt().solve(rhs);
      if (!solved.allFinite()) return result;
      for (Eigen::Index a = 0; a < m; ++a) trial[free[a]] = solved[a];
    }
    d = problem.d_free + problem.W * trial;
    std::vector<int> next = classify(trial, d, state);
    if (next == state) {
      result.exact = true;
      // Free rows may sit up to kSlack outside their bounds.
      for (Eigen::Index i = 0; i < n; ++i)
        if (box[static_cast<std::size_t>(i)]) trial[i] = std::clamp(trial[i], lo[i], hi[i]);
      // A block taken as its local box (a sticking contact) may have left the region where that
      // holds: back onto its law's admissible forces.
      row = 0;
      for (const auto& block : problem.blocks) {
        block->project(trial.segment(row, block->size()));
        row += block->size();
      }
      lambda = trial;
      return result;
    }
    state = std::move(next);
  }
  return result;
}

}  // namespace haystack::components
