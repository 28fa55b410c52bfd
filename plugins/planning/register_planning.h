#pragma once

#include "framework/factory.h"

namespace haystack::planning {

/// The planning plugin's one entry point: registers its scene components (PlanningProblem).
void registerPlanningComponents(Factory& factory);

}  // namespace haystack::planning
