#include "components/constraintsolver/generic_constraint_solver.h"
#include "components/register_components.h"

namespace haystack::components {

void registerConstraintSolverComponents(Factory& factory) {
  factory.add<GenericConstraintSolver>("GenericConstraintSolver", "",
                                       "projected block Gauss-Seidel for the constraint forces");
  factory.addAlias("BlockGaussSeidelConstraintSolver", "GenericConstraintSolver");
}

}  // namespace haystack::components
