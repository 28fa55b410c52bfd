#include "plugins/lcm/plan_broadcaster.h"

#include <cmath>
#include <filesystem>

#include "haystack_msgs/plan_progress_t.hpp"
#include "haystack_msgs/plan_result_t.hpp"
#include "plugins/lcm/message_fields.h"

namespace haystack::lcmio {

namespace {}  // namespace

haystack_msgs::plan_candidate_t candidateMessage(const planning::Evaluation& e) {
  haystack_msgs::plan_candidate_t m;
  m.index = e.index;
  m.phase = e.phase;
  m.iteration = e.iteration;
  setVec3(m.entry, e.settings.entry);
  setVec3(m.direction, e.settings.direction);
  m.depth = e.settings.depth;
  const planning::DirectionAngles angles = planning::directionAngles(e.settings.direction);
  m.azimuth = angles.azimuth;
  m.tilt = angles.tilt;
  m.f = e.terms.total;
  m.f_vessels = e.terms.vessels;
  m.f_bones = e.terms.bones;
  m.f_ablation = e.terms.ablation;
  m.f_depth = e.terms.depth;
  m.outcome = planning::outcomeName(e.outcome);
  m.reason = e.reason;
  // LCM has no infinity on every receiver's screen: -1 when there was no path.
  m.distance_to_centre = std::isfinite(e.distance_to_centre) ? e.distance_to_centre : -1.0;
  setVec3(m.tip, e.tip);
  setVec3(m.target_centre_after, e.target_centre_after);
  m.steps = e.steps;
  m.simulation_seconds = e.simulation_seconds;
  m.num_needle_points = static_cast<std::int32_t>(e.needle.size());
  for (const Vec3& p : e.needle) m.needle.push_back({p.x(), p.y(), p.z()});
  return m;
}

PlanBroadcaster::PlanBroadcaster(const std::string& url, const std::string& prefix,
                                 const std::string& scene, int budget)
    : broadcaster_(url),
      prefix_(prefix),
      scene_(scene),
      dataset_(std::filesystem::path(scene).stem().string()),
      budget_(budget),
      start_(std::chrono::steady_clock::now()) {}

void PlanBroadcaster::progress(const planning::PlanProgress& p) {
  haystack_msgs::plan_progress_t m;
  m.utime = wallMicroseconds();
  m.scene = scene_;
  m.dataset = dataset_;
  m.method = p.method;
  m.phase = p.phase;
  m.iteration = p.iteration;
  m.simulations = p.simulations;
  m.budget = budget_;
  m.elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  m.best_f = p.best_f;
  m.has_candidate = p.last != nullptr;
  m.candidate = p.last ? candidateMessage(*p.last) : candidateMessage(planning::Evaluation{});
  broadcaster_.send(prefix_ + "PLAN_PROGRESS", std::move(m), LcmBroadcaster::Delivery::kEvery);
}

void PlanBroadcaster::result(const std::string& method,
                             const planning::Evaluation& static_simulated,
                             const planning::Evaluation& best, int simulations, double seconds,
                             const std::string& stop_reason) {
  haystack_msgs::plan_result_t m;
  m.utime = wallMicroseconds();
  m.scene = scene_;
  m.dataset = dataset_;
  m.method = method;
  m.static_plan = candidateMessage(static_simulated);
  m.best = candidateMessage(best);
  m.simulations = simulations;
  m.seconds = seconds;
  m.stop_reason = stop_reason;
  broadcaster_.send(prefix_ + "PLAN_RESULT", std::move(m), LcmBroadcaster::Delivery::kEvery);
}

}  // namespace haystack::lcmio
