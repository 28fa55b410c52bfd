#include "components/controller/needle_insertion_controller.h"

#include <cmath>

#include "framework/node.h"
#include "framework/state_access.h"

namespace haystack::components {

NeedleInsertionController::NeedleInsertionController()
    : needle_(this, "needle", "MechanicalObject<Rigid3d>",
              "the needle's frames (default: the node's); the last one is the tip"),
      index_(this, "index", 0, "", "the frame that is driven (the needle's base)"),
      speed_(this, "speed", 0.04, "m/s", "insertion speed", check::positiveNumber),
      direction_(this, "direction", Vec3::Zero(), "1",
                 "direction of travel (normalised; default: from the base frame to the next)"),
      max_depth_(this, "maxDepth", 0.1, "m", "stop when the base has travelled this far",
                 check::positiveNumber),
      target_(this, "target", "MechanicalObject<Vec3d>",
              "points of a closed target surface (optional): stop once the tip has gone through"),
      target_topology_(this, "targetTopology", "topology",
                       "the target's triangles (default: the topology in the target's node)") {}

void NeedleInsertionController::init() {
  if (!findState<Rigid3Types>(*this, needle_)) return;
  const auto& x = needle_->x();
  if (*index_ >= x.size()) {
    error(index_, "frame " + std::to_string(*index_) + " out of range (the needle has " +
                      std::to_string(x.size()) + " frames)");
    return;
  }
  if (x.size() < 2) {
    error("the needle has fewer than 2 frames: no tip to follow");
    return;
  }
  Vec3 axis = *direction_;
  if (!direction_.isSet()) {
    const Index next = *index_ + 1 < x.size() ? *index_ + 1 : *index_ - 1;
    axis = x[next].center - x[*index_].center;
    if (next < *index_) axis = -axis;
  }
  if (axis.norm() == 0) {
    error(direction_, "the direction of travel is zero");
    return;
  }
  axis_ = axis.normalized();
  start_ = x[*index_].center;
  reset();
}

void NeedleInsertionController::bwdInit() {
  // After every init(): the target may sit in a node initialised after this one.
  if (target_) {
    if (!target_topology_) target_topology_.set(target_->node()->get<BaseTopology>());
    if (!target_topology_ || target_topology_->triangles().empty())
      error(
          "attribute 'target': the target needs a closed triangulated surface in its node (a "
          "MeshTopology "
          "with triangles)");
    else
      for (const auto& t : target_topology_->triangles())
        for (Index v : t)
          if (v >= target_->size()) {
            error("attribute 'target': the target's triangles refer to point " + std::to_string(v) +
                  " of " + std::to_string(target_->size()));
            return;
          }
  }
}

void NeedleInsertionController::reset() {
  depth_ = 0;
  entered_ = false;
  status_ = InsertionStatus::kInserting;
}

void NeedleInsertionController::onBeginStep(double /*time*/, double dt) {
  if (!needle_ || status_ != InsertionStatus::kInserting) return;
  depth_ = std::min(depth_ + *speed_ * dt, *max_depth_);
  needle_->x()[*index_].center = start_ + depth_ * axis_;
}

void NeedleInsertionController::onEndStep(double /*time*/, double /*dt*/) {
  if (!needle_ || status_ != InsertionStatus::kInserting) return;
  if (target_ && target_topology_) {
    const bool inside = tipInsideTarget();
    if (inside) entered_ = true;
    if (entered_ && !inside) {
      status_ = InsertionStatus::kLeftTarget;
      info("the tip left the target at a depth of " + std::to_string(depth_ * 1e3) + " mm");
      return;
    }
  }
  if (depth_ >= *max_depth_) {
    status_ = InsertionStatus::kMaximalDepth;
    info("maximal depth reached (" + std::to_string(depth_ * 1e3) + " mm)");
  }
}

bool NeedleInsertionController::tipInsideTarget() const {
  // Winding number of the closed surface around the tip: the sum of the triangles' signed solid
  // angles (Van Oosterom–Strackee) is 4π inside and 0 outside, whatever the orientation.
  const Vec3 tip = needle_->x().back().center;
  const auto& p = target_->x();
  double solid_angle = 0;
  for (const auto& t : target_topology_->triangles()) {
    const Vec3 a = p[t[0]] - tip, b = p[t[1]] - tip, c = p[t[2]] - tip;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double numerator = a.dot(b.cross(c));
    const double denominator = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    solid_angle += 2 * std::atan2(numerator, denominator);
  }
  return std::abs(solid_angle) > 2 * M_PI;
}

}  // namespace haystack::components
