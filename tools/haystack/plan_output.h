#pragma once

// What `haystack plan` prints and draws: the live progress line, the plan's summary, the
// pictures.

#include <chrono>
#include <iosfwd>
#include <mutex>
#include <string>

#include "plugins/planning/candidate_evaluator.h"
#include "tools/haystack/plan_runner.h"

namespace haystack::tools {

/// "Haystack", "Nelder-Mead (DH)", "exhaustive search (EX)", "static plan".
const char* methodName(const std::string& method);

/// The progress of a plan on stderr: on a terminal one line rewritten in place, otherwise a
/// line per report. Thread-safe.
class ProgressPrinter {
 public:
  ProgressPrinter(bool quiet, bool terminal);
  void update(const planning::PlanProgress& progress);
  /// Ends the line in place (on a terminal).
  void finish();

 private:
  bool quiet_, terminal_;
  bool open_ = false;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
};

/// The plan's summary: the static plan, the insertion settings (entry point, direction as two
/// angles and a unit vector, depth), the outcome, f and its terms, simulations and times.
void printPlan(const PlanRun& run, std::ostream& out);

/// The pictures of a plan in `dir` (made if missing): the insertion zone's cost map with its
/// components and optima (the paper's Fig. 2) and the static vs planned trajectories over the
/// static and deformed anatomy. Returns how many were written.
int writePlanPictures(PlanRun& run, const std::string& dir);

}  // namespace haystack::tools
