#include "framework/base_linear_solver.h"

namespace haystack {

bool BaseLinearSolver::addJMInvJt(const Eigen::SparseMatrix<double, Eigen::RowMajor>& j,
                                  double factor, Eigen::MatrixXd& w) {
  // One solve per row: column r of A⁻¹ Jᵀ, then W(:, r) += factor · J z.
  Eigen::VectorXd row, z;
  for (int r = 0; r < j.rows(); ++r) {
    row = Eigen::VectorXd(j.row(r).transpose());
    if (row.squaredNorm() == 0) continue;
    if (!solve(row, z)) return false;
    w.col(r) += factor * (j * z);
  }
  return true;
}

bool BaseLinearSolver::solveColumns(const Eigen::MatrixXd& b, Eigen::MatrixXd& x) {
  x.resize(b.rows(), b.cols());
  Eigen::VectorXd column, solution;
  for (Eigen::Index c = 0; c < b.cols(); ++c) {
    column = b.col(c);
    if (!solve(column, solution)) return false;
    x.col(c) = solution;
  }
  return true;
}

}  // namespace haystack
