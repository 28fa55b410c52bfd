#include "components/register_components.h"

namespace haystack::components {

void registerAllComponents(Factory& factory) {
  registerStateComponents(factory);
  registerMassComponents(factory);
  registerTopologyComponents(factory);
  registerLoaderComponents(factory);
  registerForceFieldComponents(factory);
  registerProjectiveConstraintComponents(factory);
  registerOdeSolverComponents(factory);
  registerLinearSolverComponents(factory);
  registerAnimationLoopComponents(factory);
  registerIoComponents(factory);
  registerEngineComponents(factory);
  registerMappingComponents(factory);
  registerConstraintCorrectionComponents(factory);
  registerConstraintComponents(factory);
  registerConstraintSolverComponents(factory);
  registerControllerComponents(factory);
  registerSofaCompatibility(factory);
  factory.addTemplateAlias("Vec3", "Vec3d");
  factory.addTemplateAlias("Rigid3", "Rigid3d");
  factory.addTemplateAlias("Rigid", "Rigid3d");
}

}  // namespace haystack::components
