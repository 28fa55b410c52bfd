#pragma once

// The planner on LCM (docs/lcm.md): its progress on <prefix>PLAN_PROGRESS as each phase starts
// and after each simulation, its result on <prefix>PLAN_RESULT.

#include <chrono>
#include <memory>
#include <string>

#include "haystack_msgs/plan_candidate_t.hpp"
#include "plugins/lcm/lcm_broadcaster.h"
#include "plugins/planning/candidate_evaluator.h"

namespace haystack::lcmio {

/// A simulated candidate as a message.
haystack_msgs::plan_candidate_t candidateMessage(const planning::Evaluation& evaluation);

class PlanBroadcaster {
 public:
  /// Opens `url` (throws LcmError). `budget`: the most simulations the method may use.
  PlanBroadcaster(const std::string& url, const std::string& prefix, const std::string& scene,
                  int budget);
  /// Sends one progress message (thread-safe: planners may report from their threads).
  void progress(const planning::PlanProgress& p);
  /// Sends the result: the static plan simulated, the plan, the simulations and time (s).
  void result(const std::string& method, const planning::Evaluation& static_simulated,
              const planning::Evaluation& best, int simulations, double seconds,
              const std::string& stop_reason);
  bool flush(double timeout_seconds) { return broadcaster_.flush(timeout_seconds); }
  LcmBroadcaster::Stats stats() const { return broadcaster_.stats(); }

 private:
  LcmBroadcaster broadcaster_;
  std::string prefix_, scene_, dataset_;
  int budget_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace haystack::lcmio
