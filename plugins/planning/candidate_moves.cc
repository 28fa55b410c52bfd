#include "plugins/planning/candidate_moves.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace haystack::planning {

TangentFrame tangentFrame(const Vec3& n) {
  const Vec3 reference = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  TangentFrame frame;
  frame.e1 = (reference - reference.dot(n) * n).normalized();
  frame.e2 = n.cross(frame.e1);
  return frame;
}

Vec3 rotateAbout(const Vec3& v, const Vec3& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis) * v;
}

OrientedAngle orientedAngle(const Vec3& e, const Vec3& p, const Vec3& c) {
  const Vec3 a = e - p;
  const Vec3 b = c - p;
  const Vec3 cross = a.cross(b);
  const double sine = cross.norm();
  OrientedAngle result;
  // Aligned or coincident points give no plane to turn in: no rotation.
  if (!(sine > 1e-12 * a.norm() * b.norm())) return result;
  result.angle = std::atan2(sine, a.dot(b));
  result.axis = cross / sine;
  return result;
}

bool hasGeometry(const Evaluation& e) {
  return e.outcome != Outcome::kFailed && std::isfinite(e.distance_to_centre) && !e.needle.empty();
}

Vec3 needleDirectionAt(const Evaluation& e) {
  const auto& t = e.needle;
  if (t.size() < 2) return e.settings.direction.normalized();
  // The segment nearest E_D; on a tie the later one, so that E_D at the tip gives the last.
  double nearest = std::numeric_limits<double>::infinity();
  std::size_t segment = t.size() - 2;
  for (std::size_t k = 0; k + 1 < t.size(); ++k) {
    const Vec3 d = t[k + 1] - t[k];
    const double length2 = d.squaredNorm();
    if (length2 == 0) continue;
    const double s = std::clamp((e.closest_on_path - t[k]).dot(d) / length2, 0.0, 1.0);
    const double distance = (t[k] + s * d - e.closest_on_path).norm();
    if (distance <= nearest) {
      nearest = distance;
      segment = k;
    }
  }
  const Vec3 d = t[segment + 1] - t[segment];
  return d.squaredNorm() > 0 ? Vec3(d.normalized()) : Vec3(e.settings.direction.normalized());
}

double axialMiss(const Evaluation& e) {
  if (!hasGeometry(e)) return 0;
  return (e.target_centre_after - e.closest_on_path).dot(needleDirectionAt(e));
}

double candidateDepth(const PlanningSpace& space, const Vec3& entry, const Vec3& direction,
                      double offset) {
  return std::max(space.plannedDepth(entry, direction) + offset, kMinimumDepth);
}

Displacements computeDisplacements(const PlanningSpace& space, const Evaluation& current,
                                   double offset, double p) {
  const Vec3& x = current.settings.entry;
  const Vec3& v = current.settings.direction;
  const Vec3& c = current.target_centre_after;
  const Vec3& e = current.closest_on_path;
  Displacements d;
  d.offset = offset + p * axialMiss(current);
  d.translation.entry = space.projectOnSkin(x + p * (c - e));
  d.translation.direction = v;
  d.translation.depth = candidateDepth(space, d.translation.entry, v, d.offset);
  const OrientedAngle theta = orientedAngle(e, x, c);
  d.rotation.entry = x;
  d.rotation.direction = rotateAbout(v, theta.axis, p * theta.angle).normalized();
  d.rotation.depth = candidateDepth(space, x, d.rotation.direction, d.offset);
  return d;
}

SearchRanges searchRanges(const Evaluation& initial, double lambda, double min_translation,
                          double min_angle) {
  SearchRanges r{min_translation, min_angle};
  if (!hasGeometry(initial)) return r;
  const double moved = (initial.target_centre_after - initial.target_centre_before).norm();
  const double theta =
      orientedAngle(initial.closest_on_path, initial.settings.entry, initial.target_centre_after)
          .angle;
  r.translation = std::max(lambda * moved, min_translation);
  r.angle = std::max(lambda * theta, min_angle);
  return r;
}

SkinChart skinChart(const PlanningSpace& space, const InsertionSettings& origin,
                    double depth_offset) {
  return {origin, tangentFrame(space.skinNormal(origin.entry)), depth_offset};
}

InsertionSettings chartPoint(const PlanningSpace& space, const SkinChart& chart, double u, double w,
                             double alpha, double beta) {
  const TangentFrame& f = chart.frame;
  InsertionSettings s;
  s.entry = space.projectOnSkin(chart.origin.entry + u * f.e1 + w * f.e2);
  s.direction =
      rotateAbout(rotateAbout(chart.origin.direction, f.e1, alpha), f.e2, beta).normalized();
  s.depth = candidateDepth(space, s.entry, s.direction, chart.depth_offset);
  return s;
}

double trackingDistance(const Evaluation& e) {
  if (e.outcome == Outcome::kFailed || e.outcome == Outcome::kHitObstacle || !hasGeometry(e))
    return kInfinity;
  return e.distance_to_centre;
}

int bestIndex(const std::vector<Evaluation>& evaluations) {
  if (evaluations.empty()) return -1;
  int best_reached = -1;
  int nearest = -1;
  for (int k = 0; k < static_cast<int>(evaluations.size()); ++k) {
    const Evaluation& e = evaluations[k];
    if (e.reached()) {
      if (best_reached < 0 || e.f() < evaluations[best_reached].f()) best_reached = k;
    } else if (std::isfinite(trackingDistance(e))) {
      if (nearest < 0 || trackingDistance(e) < trackingDistance(evaluations[nearest])) nearest = k;
    }
  }
  if (best_reached >= 0) return best_reached;
  return nearest >= 0 ? nearest : 0;
}

std::vector<Evaluation> evaluateChecked(CandidateEvaluator& evaluator,
                                        const std::vector<InsertionSettings>& candidates) {
  std::vector<Evaluation> results = evaluator.evaluate(candidates);
  if (results.size() != candidates.size())
    throw std::runtime_error("the candidate evaluator returned " + std::to_string(results.size()) +
                             " evaluations for " + std::to_string(candidates.size()) +
                             " candidates");
  return results;
}

PlanRecorder::PlanRecorder(std::string method, ProgressCallback progress)
    : progress_(std::move(progress)), start_(std::chrono::steady_clock::now()) {
  plan_.method = std::move(method);
}

void PlanRecorder::record(std::vector<Evaluation> batch, const std::string& phase, int iteration) {
  for (Evaluation& e : batch) {
    e.index = simulations() + 1;
    e.phase = phase;
    e.iteration = iteration;
    if (e.reached()) best_f_ = std::min(best_f_, e.f());
    plan_.evaluations.push_back(std::move(e));
    if (progress_) {
      PlanProgress report;
      report.method = plan_.method;
      report.phase = phase;
      report.iteration = iteration;
      report.simulations = simulations();
      report.best_f = best_f_;
      report.last = &plan_.evaluations.back();
      progress_(report);
    }
  }
}

DeformablePlan PlanRecorder::finish(std::string stop_reason) {
  plan_.simulations = simulations();
  if (!plan_.evaluations.empty()) {
    plan_.initial = plan_.evaluations.front();
    plan_.best = plan_.evaluations[bestIndex(plan_.evaluations)];
  }
  plan_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  plan_.stop_reason = std::move(stop_reason);
  return std::move(plan_);
}

}  // namespace haystack::planning
