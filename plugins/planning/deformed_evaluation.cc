#include "plugins/planning/deformed_evaluation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "components/controller/obstacle_geometry.h"

namespace haystack::planning {

namespace {

std::string pointMm(const Vec3& p) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "(%.1f, %.1f, %.1f) mm", p.x() * 1000, p.y() * 1000,
                p.z() * 1000);
  return buffer;
}

std::string millimetres(double metres) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f mm", metres * 1000);
  return buffer;
}

Eigen::AlignedBox3d boxOf(const std::vector<Vec3>& points) {
  Eigen::AlignedBox3d box;
  box.setEmpty();
  for (const Vec3& p : points) box.extend(p);
  return box;
}

/// The first place along the polyline (segment index + parameter) within margin of the index.
bool firstAlong(const SurfaceIndex& index, const std::vector<Vec3>& polyline, double margin,
                double& arc, Vec3& where) {
  for (std::size_t i = 0; i + 1 < polyline.size(); ++i) {
    const SegmentContact c = index.firstContact(polyline[i], polyline[i + 1], margin);
    if (c.found) {
      arc = double(i) + c.segment_parameter;
      where = c.point;
      return true;
    }
  }
  return false;
}

struct ObstacleScan {
  double distance = kInfinity;  // m, the nearest surface of the kind from the needle's axis
  bool hit = false;
  double arc = kInfinity;  // where the first hit is along the needle
  Vec3 where = Vec3::Zero();
  std::string name;
};

/// An index of a deformed surface: the static one's moved when it has the same triangles (the
/// scene's surfaces are mapped, so they keep them), else a new one.
SurfaceIndex deformedIndex(const TriangleSurface& surface, const SurfaceIndex* static_index) {
  if (static_index && static_index->triangles() == surface.triangles &&
      static_index->points().size() == surface.points.size())
    return static_index->moved(surface.points);
  return SurfaceIndex(surface);
}

/// Scans one surface: its distance from the needle within `reach`, and whether it comes within
/// the needle's radius. `index`: the surface's own (static) index, or null: the surface is then
/// indexed here (from `static_index` when it has the same triangles), if its box comes within
/// reach of the needle's.
void scan(const TriangleSurface& surface, const SurfaceIndex* index,
          const SurfaceIndex* static_index, const std::vector<Vec3>& needle,
          const Eigen::AlignedBox3d& needle_box, double reach, double radius,
          ObstacleScan& result) {
  if (surface.triangles.empty()) return;
  SurfaceIndex built;
  if (!index) {
    if (boxOf(surface.points).exteriorDistance(needle_box) > reach) return;
    built = deformedIndex(surface, static_index);
    index = &built;
  }
  const SegmentSurfaceDistance d = index->polylineDistance(needle, reach);
  if (!d.found()) return;
  result.distance = std::min(result.distance, d.distance);
  if (d.distance > radius + components::kTouchTolerance) return;
  double arc = 0;
  Vec3 where = d.on_segment;
  if (!firstAlong(*index, needle, radius, arc, where)) arc = double(d.segment);
  if (!result.hit || arc < result.arc) {
    result.hit = true;
    result.arc = arc;
    result.where = where;
    result.name = surface.name;
  }
}

bool samePoints(const TriangleSurface& a, const TriangleSurface& b) {
  return a.points == b.points && a.triangles == b.triangles;
}

}  // namespace

Evaluation evaluateDeformed(const SimulatedInsertion& insertion,
                            const StaticEnvironment& environment) {
  const PlanningParameters& p = environment.parameters();
  Evaluation e;
  e.settings = insertion.settings;
  e.needle = insertion.needle;
  e.steps = insertion.steps;
  e.setup_seconds = insertion.setup_seconds;
  e.simulation_seconds = insertion.simulation_seconds;
  e.target_centre_before = environment.targetCentre();
  e.terms = CostTerms{};
  if (!insertion.failure.empty()) {
    e.outcome = Outcome::kFailed;
    e.reason = insertion.failure;
    return e;
  }
  const std::vector<Vec3>& needle = insertion.needle;
  if (needle.size() < 2) {
    e.outcome = Outcome::kFailed;
    e.reason = "the simulation gave no needle (" + std::to_string(needle.size()) + " points)";
    return e;
  }
  const TriangleSurface& target = insertion.deformed.target;
  const EnclosedVolume target_volume = enclosedVolume(target.points, target.triangles);
  if (target.triangles.empty() || !(target_volume.volume > 0)) {
    e.outcome = Outcome::kFailed;
    e.reason = "the deformed geometry has no target volume";
    return e;
  }
  const Vec3 cd = target_volume.centroid;
  e.target_centre_after = cd;
  e.tip = needle.back();
  // E_D: the polyline's point nearest C_D.
  for (std::size_t i = 0; i + 1 < needle.size(); ++i) {
    const Vec3 d = needle[i + 1] - needle[i];
    const double l2 = d.squaredNorm();
    const double s = l2 > 0 ? std::clamp((cd - needle[i]).dot(d) / l2, 0.0, 1.0) : 0.0;
    const Vec3 x = needle[i] + s * d;
    const double distance = (x - cd).norm();
    if (distance < e.distance_to_centre) {
      e.distance_to_centre = distance;
      e.closest_on_path = x;
    }
  }

  // Obstacles within the needle's radius; f1 and f2 from the same bounded queries.
  const Eigen::AlignedBox3d needle_box = boxOf(needle);
  const double r = p.needle_radius;
  ObstacleScan bones, vessels, organs;
  const std::vector<TriangleSurface>& deformed_bones =
      insertion.deformed.bones.empty() ? environment.geometry().bones : insertion.deformed.bones;
  for (std::size_t i = 0; i < deformed_bones.size(); ++i) {
    // The bones are static: reuse the static index when the surface is the static one.
    const bool same = i < environment.geometry().bones.size() &&
                      samePoints(deformed_bones[i], environment.geometry().bones[i]);
    const SurfaceIndex* static_index =
        i < environment.boneIndexes().size() ? &environment.boneIndexes()[i] : nullptr;
    scan(deformed_bones[i], same ? static_index : nullptr, static_index, needle, needle_box,
         p.bone_distance + r, r, bones);
  }
  auto staticIndex = [](const std::vector<SurfaceIndex>& indexes, std::size_t i) {
    return i < indexes.size() ? &indexes[i] : nullptr;
  };
  for (std::size_t i = 0; i < insertion.deformed.vessels.size(); ++i)
    scan(insertion.deformed.vessels[i], nullptr, staticIndex(environment.vesselIndexes(), i),
         needle, needle_box, p.vessel_distance + r, r, vessels);
  for (std::size_t i = 0; i < insertion.deformed.organs.size(); ++i)
    scan(insertion.deformed.organs[i], nullptr, staticIndex(environment.organIndexes(), i), needle,
         needle_box, r, r, organs);

  // The terms on G_D.
  e.terms.vessels =
      proximityCost(vessels.distance < kInfinity ? std::max(0.0, vessels.distance - r) : kInfinity,
                    p.vessel_distance);
  e.terms.bones = proximityCost(
      bones.distance < kInfinity ? std::max(0.0, bones.distance - r) : kInfinity, p.bone_distance);
  Vec3 axis = Vec3::Zero();
  for (std::size_t i = needle.size() - 1; i > 0 && axis.norm() == 0; --i)
    axis = needle[i] - needle[i - 1];
  if (axis.norm() > 0) axis.normalize();
  const TriangleSurface grown = inflateSurface(target, p.ablation_margin);
  const double grown_volume = enclosedVolume(grown.points, grown.triangles).volume;
  const AblationZone zone = ablationZoneAt(grown.points, e.tip, axis, p.ablation_aspect, 0);
  e.terms.ablation = ablationCost(grown_volume, zone.volume);
  // f4: the needle's length in the body, along its axis from the point nearest the entry point
  // to the tip.
  std::size_t entry_point = 0;
  for (std::size_t i = 1; i < needle.size(); ++i)
    if ((needle[i] - insertion.settings.entry).norm() <
        (needle[entry_point] - insertion.settings.entry).norm())
      entry_point = i;
  double inserted = 0;
  for (std::size_t i = entry_point; i + 1 < needle.size(); ++i)
    inserted += (needle[i + 1] - needle[i]).norm();
  e.terms.depth = depthCost(inserted, p.max_depth);
  e.terms.total = 1;

  // How it ended.
  const ObstacleScan* hit = nullptr;
  for (const ObstacleScan* s : {&bones, &vessels, &organs})
    if (s->hit && (!hit || s->arc < hit->arc)) hit = s;
  if (!insertion.hit_bone.empty()) {
    e.outcome = Outcome::kHitObstacle;
    e.reason = insertion.hit_bone;
    return e;
  }
  if (hit) {
    e.outcome = Outcome::kHitObstacle;
    e.reason = "crossed " + hit->name + " at " + pointMm(hit->where);
    return e;
  }
  const SurfaceIndex target_index = deformedIndex(target, &environment.targetIndex());
  if (target_index.contains(e.tip)) {
    e.outcome = Outcome::kReachedTarget;
    e.reason.clear();
    e.terms.total = weightedCost(e.terms, p.weights);
    return e;
  }
  e.outcome = Outcome::kMissedTarget;
  e.reason = "missed the target: the tip " + pointMm(e.tip) + " is " +
             millimetres(target_index.closestPoint(e.tip).distance) +
             " outside it and the needle passes " + millimetres(e.distance_to_centre) +
             " from its centre";
  return e;
}

}  // namespace haystack::planning
