#include "plugins/planning/register_planning.h"

#include "plugins/planning/planning_problem.h"

namespace haystack::planning {

void registerPlanningComponents(Factory& factory) {
  factory.add<PlanningProblem>(
      "PlanningProblem", "",
      "what the needle planner needs: skin, target, obstacles by kind, the needle's guide and "
      "controller, the wall's region that follows the entry, margins and the weights of Eq. 1");
}

}  // namespace haystack::planning
