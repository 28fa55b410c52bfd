#pragma once

#include "framework/factory.h"

namespace haystack::components {

/// Registration of each category of components (one function per folder of components/).
void registerStateComponents(Factory& factory);
void registerMassComponents(Factory& factory);
void registerTopologyComponents(Factory& factory);
void registerLoaderComponents(Factory& factory);
void registerForceFieldComponents(Factory& factory);
void registerProjectiveConstraintComponents(Factory& factory);
void registerOdeSolverComponents(Factory& factory);
void registerLinearSolverComponents(Factory& factory);
void registerAnimationLoopComponents(Factory& factory);
void registerIoComponents(Factory& factory);
void registerEngineComponents(Factory& factory);
void registerMappingComponents(Factory& factory);
void registerConstraintCorrectionComponents(Factory& factory);
void registerConstraintComponents(Factory& factory);
void registerConstraintSolverComponents(Factory& factory);
void registerControllerComponents(Factory& factory);
/// SOFA's visual and GUI components, and its stateless topology helpers: accepted and ignored.
void registerSofaCompatibility(Factory& factory);

/// Every category above, in one call.
void registerAllComponents(Factory& factory);

}  // namespace haystack::components
