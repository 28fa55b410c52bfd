#include "plugins/planning/haystack_planner.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "plugins/planning/candidate_moves.h"

namespace haystack::planning {

namespace {

// Moves below these change nothing a simulation can tell apart: re-simulating the current
// candidate would only spend the search range.
constexpr double kNegligibleShift = 1e-7;  // m
constexpr double kNegligibleTurn = 1e-9;   // rad

void validate(const HaystackOptions& o) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("Haystack: " + what); };
  if (o.iter_max < 1) fail("iter_max must be >= 1, got " + std::to_string(o.iter_max));
  if (o.max_simulations < 1)
    fail("max_simulations must be >= 1, got " + std::to_string(o.max_simulations));
  if (!(o.improvement_tolerance > 0)) fail("the improvement tolerance ε2 must be > 0");
  if (!(o.p_tracking > 0) || !(o.p_refinement > 0)) fail("p_tracking and p_refinement must be > 0");
  if (!(o.range_start > 0) || !(o.range_max >= o.range_start) || !std::isfinite(o.range_max))
    fail("the search range needs 0 < range_start <= range_max < inf");
}

std::string format(double value) {
  std::ostringstream out;
  out.precision(3);
  out << value;
  return out.str();
}

bool negligible(const Evaluation& current, double p) {
  const Vec3 shift = current.target_centre_after - current.closest_on_path;
  const double turn =
      orientedAngle(current.closest_on_path, current.settings.entry, current.target_centre_after)
          .angle;
  return p * shift.norm() < kNegligibleShift && p * turn < kNegligibleTurn;
}

// The reached one of least f (the translation on a tie); -1 when neither reached.
int bestReached(const Evaluation& translation, const Evaluation& rotation) {
  if (translation.reached() && (!rotation.reached() || translation.f() <= rotation.f())) return 0;
  return rotation.reached() ? 1 : -1;
}

}  // namespace

std::vector<double> searchRangeFactors(const HaystackOptions& options) {
  std::vector<double> factors;
  for (double delta = options.range_start; delta <= options.range_max * (1 + 1e-12); delta *= 2) {
    factors.push_back(1 + delta);
    factors.push_back(1 / (1 + delta));
  }
  return factors;
}

DeformablePlan planHaystack(CandidateEvaluator& evaluator, const PlanningSpace& space,
                            const InsertionSettings& static_plan, const HaystackOptions& options,
                            const ProgressCallback& progress) {
  validate(options);
  PlanRecorder recorder("hst", progress);
  recorder.record(evaluateChecked(evaluator, {static_plan}), "initial", 0);
  Evaluation current = recorder.evaluations().back();
  if (!hasGeometry(current))
    return recorder.finish("the simulation of the static plan gave no path to track (" +
                           std::string(outcomeName(current.outcome)) + ": " + current.reason + ")");

  // The static plan's own depth offset (0 when it follows the depth rule) is where the depth
  // rule starts; Haystack then adds p · a after every simulation it moves from.
  double offset = static_plan.depth - space.plannedDepth(static_plan.entry, static_plan.direction);
  const std::vector<double> factors = searchRangeFactors(options);
  const auto range = [&](double p0) {
    return "p from " + format(p0 * factors.back()) + " to " + format(p0 * factors.end()[-2]);
  };
  int i = 0;
  std::string stop;

  // Runs one iteration of a phase: simulates the two moves of `p` from `current` in one batch.
  // Returns false (with `stop` set) when the iteration cannot run.
  const auto iterate = [&](const char* phase, double p, Displacements& moves) {
    if (i >= options.iter_max) {
      stop = std::string(phase) + ": iteration limit (" + std::to_string(options.iter_max) + ")";
      return false;
    }
    if (options.max_simulations - recorder.simulations() < 2) {
      stop = std::string(phase) + ": simulation budget (" +
             std::to_string(options.max_simulations) + ")";
      return false;
    }
    if (negligible(current, p)) {
      stop = std::string(phase) + ": the path passes through the target's centre, nothing to move";
      return false;
    }
    moves = computeDisplacements(space, current, offset, p);
    ++i;
    recorder.record(evaluateChecked(evaluator, {moves.translation, moves.rotation}), phase, i);
    return true;
  };

  // Target tracking (p = p_tracking): judged by |E_D − C_D|.
  if (!current.reached()) {
    double dist = trackingDistance(current);
    std::size_t attempt = 0;  // 0: p0 itself, k > 0: factors[k - 1]
    while (true) {
      const double p = options.p_tracking * (attempt == 0 ? 1.0 : factors[attempt - 1]);
      Displacements moves;
      if (!iterate("tracking", p, moves)) break;
      const auto& all = recorder.evaluations();
      const Evaluation& translation = all[all.size() - 2];
      const Evaluation& rotation = all[all.size() - 1];
      int chosen = bestReached(translation, rotation);
      if (chosen < 0) {
        const double d1 = trackingDistance(translation);
        const double d2 = trackingDistance(rotation);
        if (d1 < dist || d2 < dist) chosen = d1 <= d2 ? 0 : 1;
      }
      if (chosen >= 0) {
        current = chosen == 0 ? translation : rotation;
        offset = moves.offset;
        dist = trackingDistance(current);
        attempt = 0;
        if (current.reached()) break;
      } else if (attempt == factors.size()) {
        stop = "tracking: no candidate nearer the target within the search range (" +
               range(options.p_tracking) + ")";
        break;
      } else {
        ++attempt;
      }
    }
    if (!current.reached()) return recorder.finish(stop + "; target not reached");
  }

  // Refinement (p = p_refinement): judged by f; only reached candidates can improve.
  double eval = current.f();
  std::size_t attempt = 0;
  while (true) {
    const double p = options.p_refinement * (attempt == 0 ? 1.0 : factors[attempt - 1]);
    Displacements moves;
    if (!iterate("refinement", p, moves)) break;
    const auto& all = recorder.evaluations();
    const Evaluation& translation = all[all.size() - 2];
    const Evaluation& rotation = all[all.size() - 1];
    const bool t_better = translation.reached() && translation.f() < eval;
    const bool r_better = rotation.reached() && rotation.f() < eval;
    if (t_better || r_better) {
      const bool take_translation = t_better && (!r_better || translation.f() <= rotation.f());
      current = take_translation ? translation : rotation;
      offset = moves.offset;
      const double gain = eval - current.f();
      eval = current.f();
      attempt = 0;
      if (gain < options.improvement_tolerance) {
        stop = "refinement: f improved by " + format(gain) + " < " +
               format(options.improvement_tolerance);
        break;
      }
    } else if (attempt == factors.size()) {
      stop = "refinement: no improvement of f within the search range (" +
             range(options.p_refinement) + ")";
      break;
    } else {
      ++attempt;
    }
  }
  return recorder.finish("target reached; " + stop);
}

}  // namespace haystack::planning
