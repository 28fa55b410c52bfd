#include "components/projectiveconstraint/fixed_constraint.h"
#include "components/register_components.h"

namespace haystack::components {

void registerProjectiveConstraintComponents(Factory& factory) {
  factory.add<FixedConstraint<Vec3Types>>("FixedProjectiveConstraint", "Vec3d",
                                          "holds nodes at their initial position");
  factory.add<FixedConstraint<Rigid3Types>>("FixedProjectiveConstraint", "Rigid3d");
  factory.addAlias("FixedConstraint", "FixedProjectiveConstraint");
}

}  // namespace haystack::components
