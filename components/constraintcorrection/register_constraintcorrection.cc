#include "components/constraintcorrection/linear_solver_constraint_correction.h"
#include "components/constraintcorrection/uncoupled_constraint_correction.h"
#include "components/register_components.h"

namespace haystack::components {

void registerConstraintCorrectionComponents(Factory& factory) {
  factory.add<LinearSolverConstraintCorrection>(
      "LinearSolverConstraintCorrection", "",
      "response to constraint forces from the object's own factorisation");
  factory.add<UncoupledConstraintCorrection>("UncoupledConstraintCorrection", "",
                                             "a fixed node-by-node compliance");
}

}  // namespace haystack::components
