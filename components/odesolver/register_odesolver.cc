#include "components/odesolver/euler_implicit_solver.h"
#include "components/register_components.h"

namespace haystack::components {

void registerOdeSolverComponents(Factory& factory) {
  factory.add<EulerImplicitSolver>("EulerImplicitSolver", "",
                                   "backward Euler, one linearisation per step");
  factory.addAlias("EulerImplicit", "EulerImplicitSolver");
  // SOFA's newest name of the same solver.
  factory.addAlias("EulerImplicitIntegrationScheme", "EulerImplicitSolver");
}

}  // namespace haystack::components
