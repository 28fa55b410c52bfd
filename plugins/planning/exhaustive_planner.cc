#include "plugins/planning/exhaustive_planner.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "plugins/planning/candidate_moves.h"

namespace haystack::planning {

namespace {

void validate(const ExhaustiveOptions& o) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("EX: " + what); };
  if (o.budget < 1)
    fail("the simulation budget must be >= 1 (the static plan's simulation), got " +
         std::to_string(o.budget));
  if (!(o.lambda > 0)) fail("lambda must be > 0");
  if (!(o.min_translation > 0) || !(o.min_angle > 0)) fail("the ranges' floors must be > 0");
  if (o.batch_factor < 1) fail("batch_factor must be >= 1");
}

// Uniform in [−1, 1] from 53 bits of the generator: the same on every standard library (the
// distributions of <random> are not specified bit for bit).
double symmetricUniform(std::mt19937_64& generator) {
  return 2 * (static_cast<double>(generator() >> 11) * 0x1.0p-53) - 1;
}

}  // namespace

DeformablePlan planExhaustive(CandidateEvaluator& evaluator, const PlanningSpace& space,
                              const InsertionSettings& static_plan,
                              const ExhaustiveOptions& options, const ProgressCallback& progress) {
  validate(options);
  PlanRecorder recorder("ex", progress);
  recorder.record(evaluateChecked(evaluator, {static_plan}), "initial", 0);
  const Evaluation initial = recorder.evaluations().front();
  const SearchRanges ranges =
      searchRanges(initial, options.lambda, options.min_translation, options.min_angle);
  const double offset = static_plan.depth -
                        space.plannedDepth(static_plan.entry, static_plan.direction) +
                        axialMiss(initial);
  const SkinChart chart = skinChart(space, static_plan, offset);

  // Drawn before any simulation, so that the sequence depends only on the seed.
  std::mt19937_64 generator(options.seed);
  std::vector<InsertionSettings> samples;
  samples.reserve(options.budget - 1);
  for (int k = 1; k < options.budget; ++k) {
    std::array<double, 4> s;
    for (double& value : s) value = symmetricUniform(generator);
    samples.push_back(chartPoint(space, chart, s[0] * ranges.translation, s[1] * ranges.translation,
                                 s[2] * ranges.angle, s[3] * ranges.angle));
  }

  const std::size_t batch =
      static_cast<std::size_t>(std::max(1, evaluator.concurrency()) * options.batch_factor);
  int iteration = 0;
  for (std::size_t first = 0; first < samples.size(); first += batch) {
    const std::size_t last = std::min(samples.size(), first + batch);
    const std::vector<InsertionSettings> candidates(samples.begin() + first,
                                                    samples.begin() + last);
    recorder.record(evaluateChecked(evaluator, candidates), "sample", ++iteration);
  }
  return recorder.finish("simulation budget of " + std::to_string(options.budget) + " spent");
}

}  // namespace haystack::planning
