#include "plugins/planning/downhill_planner.h"

#include <cmath>
#include <exception>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "plugins/planning/candidate_moves.h"
#include "plugins/planning/nelder_mead.h"

namespace haystack::planning {

namespace {

void validate(const DownhillOptions& o) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("DH: " + what); };
  if (o.max_simulations < 2)
    fail(
        "max_simulations must be >= 2 (the static plan's simulation and one of the simplex), "
        "got " +
        std::to_string(o.max_simulations));
  if (!(o.f_tolerance >= 0)) fail("the f tolerance must be >= 0");
  if (!(o.step_share > 0) || !(o.lambda > 0)) fail("step_share and lambda must be > 0");
  if (!(o.min_translation > 0) || !(o.min_angle > 0)) fail("the ranges' floors must be > 0");
  if (!(o.miss_scale > 0)) fail("miss_scale must be > 0");
}

}  // namespace

double downhillObjective(const Evaluation& e, double miss_scale) {
  if (e.reached()) return e.f();
  if (!hasGeometry(e)) return 3;
  const double d = e.distance_to_centre;
  return (e.outcome == Outcome::kHitObstacle ? 2 : 1) + d / (d + miss_scale);
}

DeformablePlan planDownhill(CandidateEvaluator& evaluator, const PlanningSpace& space,
                            const InsertionSettings& static_plan, const DownhillOptions& options,
                            const ProgressCallback& progress) {
  validate(options);
  PlanRecorder recorder("dh", progress);
  recorder.record(evaluateChecked(evaluator, {static_plan}), "initial", 0);
  const Evaluation initial = recorder.evaluations().front();
  const SearchRanges ranges =
      searchRanges(initial, options.lambda, options.min_translation, options.min_angle);
  const double offset = static_plan.depth -
                        space.plannedDepth(static_plan.entry, static_plan.direction) +
                        axialMiss(initial);
  const SkinChart chart = skinChart(space, static_plan, offset);

  // NLopt calls back through C: an exception must not cross it. The first one is kept, the
  // remaining calls return the worst value without simulating, and it is thrown afterwards.
  std::exception_ptr error;
  int iteration = 0;
  const auto objective = [&](const std::vector<double>& x) -> double {
    if (error) return 3;
    try {
      recorder.record(
          evaluateChecked(evaluator, {chartPoint(space, chart, x[0], x[1], x[2], x[3])}), "simplex",
          ++iteration);
      return downhillObjective(recorder.evaluations().back(), options.miss_scale);
    } catch (...) {
      error = std::current_exception();
      return 3;
    }
  };
  NelderMeadOptions nm;
  const double step = options.step_share * ranges.translation;
  const double turn = options.step_share * ranges.angle;
  nm.initial_step = {step, step, turn, turn};
  nm.f_tolerance = options.f_tolerance;
  nm.max_evaluations = options.max_simulations - 1;
  const NelderMeadResult result = minimizeNelderMead(objective, {0, 0, 0, 0}, nm);
  if (error) std::rethrow_exception(error);

  std::string stop;
  if (result.stop_reason == "f tolerance") {
    std::ostringstream tolerance;
    tolerance << options.f_tolerance;
    stop = "f tolerance: the simplex's best and worst f within " + tolerance.str() +
           " (NLopt ftol_abs)";
  } else if (result.stop_reason == "evaluation budget") {
    stop = "simulation budget (" + std::to_string(options.max_simulations) + ")";
  } else {
    stop = "Nelder-Mead: " + result.stop_reason;
  }
  return recorder.finish(stop);
}

}  // namespace haystack::planning
