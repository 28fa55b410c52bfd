#include "components/constraint/bilateral_lagrangian_constraint.h"
#include "components/register_components.h"

namespace haystack::components {

void registerConstraintComponents(Factory& factory) {
  factory.add<BilateralLagrangianConstraint>("BilateralLagrangianConstraint", "Vec3d",
                                             "points of two objects held together");
  factory.addAlias("BilateralInteractionConstraint", "BilateralLagrangianConstraint");
}

}  // namespace haystack::components
