#pragma once

#include <string>

#include "framework/base_mechanical_state.h"
#include "framework/base_topology.h"
#include "framework/component.h"
#include "framework/data.h"
#include "framework/link.h"

namespace haystack::components {

/// Why the insertion ended, or that it goes on.
enum class InsertionStatus {
  kInserting,
  kMaximalDepth,  // the base travelled maxDepth
  kLeftTarget,    // the tip entered the target and came out of it
};

/// Drives a needle's base along a straight line at a constant speed (the paper: 4 cm/s), as a
/// surgeon's hand or a robot would: before every step the base frame (`index`, to be held by a
/// FixedConstraint so the solvers leave it where it is put) is moved to start + depth·direction,
/// depth = speed·t. It stops at `maxDepth`, or, with a `target` (a closed triangulated surface
/// whose points follow the tissue, e.g. a tumour mapped on the liver), when the needle tip (the
/// last frame), having entered the target, leaves it.
class NeedleInsertionController : public Component {
 public:
  NeedleInsertionController();
  void init() override;
  void bwdInit() override;
  void reset() override;
  void onBeginStep(double time, double dt) override;
  void onEndStep(double time, double dt) override;

  InsertionStatus status() const { return status_; }
  /// m: how far the base has been pushed.
  double depth() const { return depth_; }
  /// Whether the tip has been inside the target.
  bool enteredTarget() const { return entered_; }

 private:
  bool tipInsideTarget() const;

  Link<MechanicalState<Rigid3Types>> needle_;
  Data<Index> index_;
  Data<double> speed_;
  Data<Vec3> direction_;
  Data<double> max_depth_;
  Link<MechanicalState<Vec3Types>> target_;
  Link<BaseTopology> target_topology_;
  Vec3 start_ = Vec3::Zero();
  Vec3 axis_ = Vec3::UnitX();
  double depth_ = 0;  // m
  bool entered_ = false;
  InsertionStatus status_ = InsertionStatus::kInserting;
};

}  // namespace haystack::components
