#include "components/odesolver/euler_implicit_solver.h"
#include "components/register_components.h"

namespace haystack::components {

void registerOdeSolverComponents(Factory& factory) {
  factory.add<EulerImplicitSolver>("EulerImplicitSolver", "",
                                   "backward Euler, one linearisation per step");
  factory.addAlias("EulerImplicit", "EulerImplicitSolver");
}

}  // namespace haystack::components
