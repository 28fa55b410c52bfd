#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "framework/base_linear_solver.h"
#include "framework/base_rotation_finder.h"
#include "framework/data.h"
#include "framework/link.h"

namespace haystack::components {

/// A preconditioner that follows the rotations of a corotational body (SOFA's
/// WarpPreconditioner): the inner solver factorises the system A_f of some step f; later systems
/// A ≈ Q A_f Qᵀ, with Q per node the rotation since step f (from a rotation finder such as the
/// TetrahedronFEMForceField), are solved as Q A_f⁻¹ Qᵀ b. A corotational body's matrix changes
/// mostly by those rotations, so one factorisation stays a good preconditioner through large
/// motions. The iterative solver decides when to refactorise (setSystem) and otherwise hands each
/// new system to followSystem(), which only updates the rotations.
class WarpPreconditioner : public BaseLinearSolver {
 public:
  WarpPreconditioner();
  void init() override;
  /// State: the node rotations at the inner solver's last factorisation and since, the rotated
  /// state's offset, the counters. The factorisation is the inner solver's state.
  void saveState(StateArchive& out) const override;
  void restoreState(const StateArchive& in) override;
  void setSystem(const LinearSystem& system) override;
  void followSystem(const LinearSystem& system) override;
  bool solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) override;
  /// Every column turned, then one solve of the inner solver for all of them.
  bool solveColumns(const Eigen::MatrixXd& b, Eigen::MatrixXd& x) override;
  std::string lastSolveSummary() const override;
  /// J Q A_f⁻¹ Qᵀ Jᵀ: J's rows turned by the node rotations, then the inner solver's.
  bool addJMInvJt(const Eigen::SparseMatrix<double, Eigen::RowMajor>& j, double factor,
                  Eigen::MatrixXd& w) override;

  /// How many times the inner solver factorised since init.
  int refactorizations() const { return refactorizations_; }

 private:
  /// y = Qᵀ x (transpose) or Q x, node by node on the rotated state's DoFs.
  void rotate(const Eigen::VectorXd& x, Eigen::VectorXd& y, bool transpose) const;

  Link<BaseLinearSolver> inner_;
  Link<BaseRotationFinder> rotation_finder_;
  long systems_seen_ = 0;
  int refactorizations_ = 0;
  long offset_ = -1;                // first DoF of the rotated state in the system's vectors
  std::vector<Mat3> at_factor_;     // node rotations when the inner solver last factorised
  std::vector<Mat3> since_factor_;  // Q: rotation of each node since then
  std::vector<Mat3> current_;       // scratch
  Eigen::VectorXd rotated_, inner_solution_;
};

}  // namespace haystack::components
