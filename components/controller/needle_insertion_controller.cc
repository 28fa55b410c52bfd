#include "components/controller/needle_insertion_controller.h"

#include <cmath>
#include <cstdio>

#include "framework/node.h"
#include "framework/state_access.h"

namespace haystack::components {

const char* insertionStatusName(InsertionStatus status) {
  switch (status) {
    case InsertionStatus::kInserting:
      return "inserting";
    case InsertionStatus::kMaximalDepth:
      return "maximal depth";
    case InsertionStatus::kLeftTarget:
      return "left target";
    case InsertionStatus::kHitObstacle:
      return "hit obstacle";
  }
  return "?";
}

namespace {

/// The first point index of `triangles` that is not below `points`, if any.
std::optional<Index> pointOutOfRange(const std::vector<Triangle>& triangles, std::size_t points) {
  for (const auto& t : triangles)
    for (Index v : t)
      if (v >= points) return v;
  return std::nullopt;
}

}  // namespace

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
                       "the target's triangles (default: the topology in the target's node)"),
      obstacles_(this, "obstacles", "MechanicalObject<Vec3d>",
                 "surfaces the needle must not meet (ribs, bones; optional), each with its "
                 "triangles in its node: the insertion ends as 'hit obstacle' when the shaft "
                 "touches one"),
      obstacle_margin_(this, "obstacleMargin", 0.0, "m",
                       "the shaft meets an obstacle when its axis comes this close (e.g. the "
                       "needle's radius; 0: when the axis crosses or touches the surface)",
                       check::nonNegativeNumber) {}

void NeedleInsertionController::init() {
  depth_ = 0;
  entered_ = false;
  status_ = InsertionStatus::kInserting;
  hit_.reset();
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
  if (!(axis.norm() > 0) || !axis.allFinite()) {
    error(direction_, "the direction of travel is zero");
    return;
  }
  axis_ = axis.normalized();
  start_ = x[*index_].center;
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
    else if (const auto v = pointOutOfRange(target_topology_->triangles(), target_->size())) {
      error("attribute 'target': the target's triangles refer to point " + std::to_string(*v) +
            " of " + std::to_string(target_->size()));
      return;
    }
  }
  // The obstacles' surfaces, each from the topology in its node.
  obstacle_grids_.clear();
  for (MechanicalState<Vec3Types>* state : obstacles_) {
    const auto* topology = state->node()->get<BaseTopology>();
    if (!topology || topology->triangles().empty()) {
      error(obstacles_, state->path() +
                            " has no triangles: an obstacle needs its surface in its node (a "
                            "MeshTopology or TriangleSetTopologyContainer with triangles)");
      continue;
    }
    if (const auto v = pointOutOfRange(topology->triangles(), state->size())) {
      error(obstacles_, "the triangles of " + topology->path() + " refer to point " +
                            std::to_string(*v) + " of " + std::to_string(state->size()) + " in " +
                            state->path());
      continue;
    }
    obstacle_grids_.push_back({state, topology, {}, {}});
  }
}

void NeedleInsertionController::saveState(StateArchive& out) const {
  out.save(depth_);
  out.save(entered_);
  out.save(status_);
  out.save(hit_);
}

void NeedleInsertionController::restoreState(const StateArchive& in) {
  in.restore(depth_);
  in.restore(entered_);
  in.restore(status_);
  in.restore(hit_);
}

void NeedleInsertionController::onBeginStep(double /*time*/, double dt) {
  if (!needle_ || status_ != InsertionStatus::kInserting) return;
  depth_ = std::min(depth_ + *speed_ * dt, *max_depth_);
  needle_->x()[*index_].center = start_ + depth_ * axis_;
}

void NeedleInsertionController::onEndStep(double /*time*/, double /*dt*/) {
  if (!needle_ || status_ != InsertionStatus::kInserting) return;
  if (!obstacle_grids_.empty()) {
    if (auto hit = findObstacleHit()) {
      hit_ = std::move(hit);
      status_ = InsertionStatus::kHitObstacle;
      char where[160];
      std::snprintf(where, sizeof where,
                    " (triangle %u) at (%.2f, %.2f, %.2f) mm, %.1f mm behind the tip, at a depth "
                    "of %.1f mm",
                    unsigned(hit_->triangle), hit_->point.x() * 1e3, hit_->point.y() * 1e3,
                    hit_->point.z() * 1e3, hit_->from_tip * 1e3, depth_ * 1e3);
      info("hit obstacle " + hit_->path + where);
      return;
    }
  }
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

std::optional<ObstacleHit> NeedleInsertionController::findObstacleHit() {
  const auto& frames = needle_->x();
  const double margin = *obstacle_margin_;
  const double reach = margin + kTouchTolerance;
  // Arc length along the axis from the tip (the last frame) back to each frame.
  std::vector<double>& from_tip = from_tip_;
  from_tip.assign(frames.size(), 0.0);
  for (std::size_t i = frames.size() - 1; i-- > 0;)
    from_tip[i] = from_tip[i + 1] + (frames[i + 1].center - frames[i].center).norm();
  std::optional<ObstacleHit> best;
  for (std::size_t k = 0; k < obstacle_grids_.size(); ++k) {
    Obstacle& obstacle = obstacle_grids_[k];
    const auto& points = obstacle.state->x();
    if (obstacle.grid.empty() || obstacle.grid_points != points) {
      obstacle.grid.build(points, obstacle.topology->triangles());
      obstacle.grid_points = points;
    }
    const auto& triangles = obstacle.topology->triangles();
    for (std::size_t i = 0; i + 1 < frames.size(); ++i) {
      const Vec3& p = frames[i].center;
      const Vec3& q = frames[i + 1].center;
      obstacle.grid.candidates(p.cwiseMin(q).array() - reach, p.cwiseMax(q).array() + reach,
                               candidates_);
      for (Index t : candidates_) {
        const auto& tri = triangles[t];
        const SegmentTriangleContact c =
            closestSegmentTriangle(p, q, points[tri[0]], points[tri[1]], points[tri[2]]);
        if (c.distance > reach) continue;
        const double s = from_tip[i + 1] + (1 - c.segment_parameter) * (q - p).norm();
        if (best && s >= best->from_tip) continue;
        best = ObstacleHit{Index(k),      obstacle.state->path(), t, Index(i),
                           c.on_triangle, c.on_segment,           s, depth_};
      }
    }
  }
  return best;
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
