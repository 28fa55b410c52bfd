#pragma once

#include <set>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "components/animationloop/step_check.h"
#include "framework/base_animation_loop.h"
#include "framework/base_constraint.h"
#include "framework/base_constraint_correction.h"
#include "framework/base_constraint_solver.h"
#include "framework/constraint_set.h"
#include "framework/data.h"
#include "framework/link.h"

namespace haystack::components {

/// One step with Lagrangian constraints (SOFA's FreeMotionAnimationLoop; paper Eq. 10–14):
/// (1) every ODE solver integrates its objects without constraint forces (the free motion);
/// (2) the constraints add their rows at the free positions: Jacobians H, free violations,
///     laws; each constrained object's constraint correction adds its compliance to
///     W = Σ H C Hᵀ;
/// (3) the constraint solver finds the forces λ;
/// (4) each constrained object moves by its response to Hᵀ λ, and the constraints are told λ.
/// (5) the states are checked (StepCheck), then the end-step events.
/// When W is approximate (from a preconditioner), the rows do not move exactly by W λ; then up to
/// `refinements` passes solve again for the remaining violation, with W as improved by the
/// corrections that can (BaseConstraintCorrection::improveCompliance), and move the objects by
/// the response to the change of λ, until the rows' motion agrees with W λ to
/// `refinementTolerance`.
/// With `parallelODESolving` (SOFA's attribute), (1), the compliances of (2) and the motions of
/// (4) run object by object as tasks on the scene's thread pool (Node::threadPool(): the wall
/// and the liver side by side; on the stepping thread when the scene has no pool or the pool's
/// threads are busy with other instances); each object's share is summed in the sequential
/// order, so the result is the same to the bit however the tasks ran.
class FreeMotionAnimationLoop : public BaseAnimationLoop {
 public:
  FreeMotionAnimationLoop();
  void init() override;
  void step(Node& root, double dt) override;
  /// No state: the last step's rows, W and λ are rebuilt by the next step before they are read
  /// (the warm starts are the constraints'). A restore clears them, so the accessors below then
  /// read as before the first step.
  void restoreState(const StateArchive& in) override;

  /// The last step's constraint rows, compliance and forces (for reports and tests).
  const ConstraintSet& lastConstraints() const { return set_; }
  const Eigen::MatrixXd& lastCompliance() const { return w_; }
  const Eigen::VectorXd& lastLambda() const { return lambda_; }
  /// Refinement passes made in the last step.
  int lastRefinements() const { return last_refinements_; }
  /// The most tasks issued at once in the last step (parallelODESolving), 0 if none.
  int lastParallelTasks() const { return last_parallel_tasks_; }

 private:
  /// Each constraint correction with the rows it responds to: a state's own rows, and those of
  /// the states mapped from it (sent through the mappings' Jacobians, H_in = H_out J, as SOFA
  /// does). Rows on an object that no ODE solver integrates and that has no correction hold it
  /// where it is (a fixed anchor); rows on an integrated object without one are an error.
  std::vector<std::pair<BaseConstraintCorrection*, ConstraintJacobian>> respondingObjects(
      Node& root);

  Data<int> refinements_;
  Data<double> refinement_tolerance_;
  Data<bool> parallel_ode_solving_;
  Link<BaseConstraintSolver> constraint_solver_;
  int last_refinements_ = 0;
  int last_parallel_tasks_ = 0;
  ConstraintSet set_;
  Eigen::MatrixXd w_;
  Eigen::VectorXd lambda_;
  // parallelODESolving: each responding object's share of W and of the rows' motion (kept
  // between steps so that their storage is reused).
  std::vector<Eigen::MatrixXd> w_parts_;
  std::vector<Eigen::VectorXd> moved_parts_;
  // Anchors already reported (diagnostics only).
  std::set<const BaseMechanicalState*> anchors_reported_;
  StepCheck check_;
};

}  // namespace haystack::components
