#include "components/constraint/bilateral_lagrangian_constraint.h"
#include "components/constraint/needle_insertion_constraint.h"
#include "components/register_components.h"

namespace haystack::components {

void registerConstraintComponents(Factory& factory) {
  factory.add<BilateralLagrangianConstraint>("BilateralLagrangianConstraint", "Vec3d",
                                             "points of two objects held together");
  factory.addAlias("BilateralInteractionConstraint", "BilateralLagrangianConstraint");
  factory.add<NeedleInsertionConstraint>(
      "NeedleInsertionConstraint", "",
      "a needle puncturing, cutting and sliding in a tissue (puncture, cutting, friction)");
}

}  // namespace haystack::components
