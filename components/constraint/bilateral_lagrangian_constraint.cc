#include "components/constraint/bilateral_lagrangian_constraint.h"

#include "components/constraintsolver/constraint_laws.h"

#include "framework/node.h"
#include "framework/state_access.h"

namespace haystack::components {

BilateralLagrangianConstraint::BilateralLagrangianConstraint()
    : first_point_(this, "first_point", {}, "", "nodes of object1"),
      second_point_(this, "second_point", {}, "", "nodes of object2 (one per first_point)"),
      object1_(this, "object1", "MechanicalObject<Vec3d>", "the first state (default: the node's)"),
      object2_(this, "object2", "MechanicalObject<Vec3d>", "the second state (default: object1)") {}

void BilateralLagrangianConstraint::init() {
  if (!object1_) findState<Vec3Types>(*this, object1_);
  if (!object2_) object2_.set(object1_.get());
  if (!object1_ || !object2_) return;
  if (first_point_->size() != second_point_->size()) {
    error(second_point_, "expected one index per first_point (" +
                             std::to_string(first_point_->size()) + "), got " +
                             std::to_string(second_point_->size()));
    return;
  }
}

void BilateralLagrangianConstraint::bwdInit() {
  // After every init(): the objects may sit in child nodes, initialised after this one.
  if (!object1_ || !object2_) return;
  for (Index i : *first_point_)
    if (i >= object1_->size())
      error(first_point_, "index " + std::to_string(i) + " out of range (object1 has " +
                              std::to_string(object1_->size()) + " nodes)");
  for (Index i : *second_point_)
    if (i >= object2_->size())
      error(second_point_, "index " + std::to_string(i) + " out of range (object2 has " +
                               std::to_string(object2_->size()) + " nodes)");
  forces_.assign(first_point_->size(), Vec3::Zero());
}

void BilateralLagrangianConstraint::saveState(StateArchive& out) const { out.save(forces_); }

void BilateralLagrangianConstraint::restoreState(const StateArchive& in) { in.restore(forces_); }

void BilateralLagrangianConstraint::buildConstraints(ConstraintSet& set) {
  if (!object1_ || !object2_) return;
  for (std::size_t i = 0; i < first_point_->size(); ++i) {
    const Index a = (*first_point_)[i], b = (*second_point_)[i];
    const Index row = set.addBlock(std::make_unique<BilateralResolution>(3));
    const Vec3 gap = object2_->x()[b] - object1_->x()[a];
    for (int c = 0; c < 3; ++c) {
      const Vec3 axis = Vec3::Unit(c);
      set.addVec3(row + c, object2_.get(), b, axis);
      set.addVec3(row + c, object1_.get(), a, -axis);
      set.setViolation(row + c, gap[c]);
      set.setInitialGuess(row + c, forces_[i][c]);  // warm start from the last step
    }
  }
}

void BilateralLagrangianConstraint::finishStep(Index /*first_row*/,
                                               const Eigen::Ref<const Eigen::VectorXd>& lambda) {
  for (std::size_t i = 0; i < forces_.size() && 3 * i + 2 < static_cast<std::size_t>(lambda.size());
       ++i)
    forces_[i] = lambda.segment<3>(static_cast<long>(3 * i));
}

}  // namespace haystack::components
