#pragma once

#include <vector>

#include <Eigen/Core>

#include "framework/base_constraint_correction.h"
#include "framework/base_mapping.h"
#include "framework/data.h"
#include "framework/link.h"

namespace haystack::components {

/// A fixed, node-by-node compliance (SOFA's UncoupledConstraintCorrection): each node moves by
/// C_n times the constraint force on it, independently of the others; cheap, for objects whose
/// coupling does not matter (a rigid tool, a probe). Vec3d: one compliance per node (m/N) or one
/// for all; Rigid3d: 7 values per node, the translational compliance then the symmetric 3x3
/// rotational one (xx xy xz yy yz zz, rad/(N·m)), as SOFA writes it.
class UncoupledConstraintCorrection : public BaseConstraintCorrection {
 public:
  UncoupledConstraintCorrection();
  void init() override;
  /// Finds the mappings that carry states from this one (in its node's subtree), which a
  /// correction must move along: it moves its state directly, not through an ODE system.
  void bwdInit() override;
  BaseMechanicalState* state() const override { return state_.get(); }
  void addCompliance(const ConstraintJacobian& h, Eigen::MatrixXd& w) override;
  void applyCorrection(const ConstraintJacobian& h, const Eigen::VectorXd& lambda,
                       Eigen::VectorXd& row_motion) override;

 private:
  /// The compliance block of node n (derivDim x derivDim).
  Eigen::MatrixXd nodeCompliance(Index n) const;
  /// C as a sparse (numDofs x numDofs) matrix.
  Eigen::SparseMatrix<double> complianceMatrix() const;

  Data<std::vector<double>> compliance_;
  Data<double> default_compliance_;
  Link<BaseMechanicalState> state_;
  Eigen::SparseMatrix<double> compliance_matrix_;  // C, built at init (m/N, rad/(N m))
  std::vector<BaseMapping*> carried_;  // mappings from the state down, inputs before outputs
};

}  // namespace haystack::components
