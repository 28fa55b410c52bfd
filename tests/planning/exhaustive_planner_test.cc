// EX on the analytic stand-in: the samples stay within the ranges set by the static plan's
// simulation (with their floors), the best is the least f of the samples, the budget is spent
// exactly, the seed decides the samples, a budget of 0 is an error.

#include "plugins/planning/exhaustive_planner.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tests/planning/analytic_insertion.h"

namespace haystack::planning {
namespace {

using analytic::AnalyticInsertion;
using analytic::FlatSkin;
using analytic::Parameters;
using analytic::staticPlan;

constexpr double kDegree = 0.017453292519943295;

// (u, w, α, β) of a sample around a static plan straight down (v_S = −z) on the skin z = 0,
// whose tangent frame is (x, y): v = R_y(β) R_x(α) (0, 0, −1) = (−sin β cos α, sin α,
// −cos β cos α).
struct Sample {
  double u, w, alpha, beta;
};
Sample sampleOf(const InsertionSettings& s, const InsertionSettings& origin) {
  const Vec3& v = s.direction;
  return {s.entry.x() - origin.entry.x(), s.entry.y() - origin.entry.y(), std::asin(v.y()),
          std::atan2(-v.x(), -v.z())};
}

// The ranges from the static plan's simulation, as §5.3 defines them (λ = 2) with the floors.
struct Ranges {
  double translation, angle;
};
Ranges expectedRanges(const Evaluation& initial) {
  const Vec3 a = initial.closest_on_path - initial.settings.entry;
  const Vec3 b = initial.target_centre_after - initial.settings.entry;
  const double theta = std::acos(a.normalized().dot(b.normalized()));
  return {std::max(2 * (initial.target_centre_after - initial.target_centre_before).norm(), 0.002),
          std::max(2 * theta, kDegree)};
}

void expectSamplesWithinRanges(const DeformablePlan& plan, const FlatSkin& space,
                               const InsertionSettings& start, const Ranges& ranges) {
  const Evaluation& initial = plan.evaluations.front();
  const double a0 = (initial.target_centre_after - initial.closest_on_path)
                        .dot((initial.needle.end()[-1] - initial.needle.end()[-2]).normalized());
  // Signed extremes of u, w, α, β over the samples.
  double low[4] = {0, 0, 0, 0}, high[4] = {0, 0, 0, 0};
  for (std::size_t k = 1; k < plan.evaluations.size(); ++k) {
    const InsertionSettings& s = plan.evaluations[k].settings;
    EXPECT_EQ(plan.evaluations[k].phase, "sample");
    EXPECT_EQ(s.entry.z(), 0);
    const Sample q = sampleOf(s, start);
    EXPECT_LE(std::abs(q.u), ranges.translation) << "sample " << k;
    EXPECT_LE(std::abs(q.w), ranges.translation) << "sample " << k;
    EXPECT_LE(std::abs(q.alpha), ranges.angle * (1 + 1e-12)) << "sample " << k;
    EXPECT_LE(std::abs(q.beta), ranges.angle * (1 + 1e-12)) << "sample " << k;
    EXPECT_NEAR(s.depth, space.plannedDepth(s.entry, s.direction) + a0, 1e-12);
    const double values[4] = {q.u, q.w, q.alpha, q.beta};
    for (int i = 0; i < 4; ++i) {
      low[i] = std::min(low[i], values[i]);
      high[i] = std::max(high[i], values[i]);
    }
  }
  // And they fill the ranges on both sides.
  const double range[4] = {ranges.translation, ranges.translation, ranges.angle, ranges.angle};
  for (int i = 0; i < 4; ++i) {
    EXPECT_LT(low[i], -0.95 * range[i]) << "variable " << i;
    EXPECT_GT(high[i], 0.95 * range[i]) << "variable " << i;
  }
}

TEST(PlanningExhaustive, SamplesStayWithinTheRanges) {
  const Parameters parameters;
  const FlatSkin space(parameters.centre);
  const InsertionSettings start = staticPlan(parameters);
  AnalyticInsertion evaluator(parameters);
  ExhaustiveOptions options;
  options.budget = 300;
  const DeformablePlan plan = planExhaustive(evaluator, space, start, options);
  const Ranges ranges = expectedRanges(plan.initial);
  // Above the floors here: the target moves by 8.6 mm, θ is about 7°.
  EXPECT_GT(ranges.translation, 0.01);
  EXPECT_GT(ranges.angle, 5 * kDegree);
  expectSamplesWithinRanges(plan, space, start, ranges);
}

TEST(PlanningExhaustive, RangesHaveFloorsWhenTheTargetHardlyMoves) {
  Parameters parameters;
  parameters.shift = Vec3::Zero();
  parameters.drag = Mat3::Zero();
  parameters.push = 0.0001;  // 0.1 mm: the static plan reaches, on the centre
  parameters.bend = 0;
  const FlatSkin space(parameters.centre);
  const InsertionSettings start = staticPlan(parameters);
  AnalyticInsertion evaluator(parameters);
  ExhaustiveOptions options;
  options.budget = 300;
  const DeformablePlan plan = planExhaustive(evaluator, space, start, options);
  ASSERT_TRUE(plan.initial.reached());
  const Ranges ranges = expectedRanges(plan.initial);
  EXPECT_EQ(ranges.translation, 0.002);
  EXPECT_EQ(ranges.angle, kDegree);
  expectSamplesWithinRanges(plan, space, start, ranges);
}

TEST(PlanningExhaustive, BestIsTheLeastFOfTheSamples) {
  const Parameters parameters;
  const FlatSkin space(parameters.centre);
  AnalyticInsertion evaluator(parameters);
  ExhaustiveOptions options;
  options.budget = 200;
  const DeformablePlan plan = planExhaustive(evaluator, space, staticPlan(parameters), options);
  double least = 1;
  int reached = 0;
  for (const Evaluation& e : plan.evaluations) {
    least = std::min(least, e.f());
    reached += e.reached();
  }
  ASSERT_GT(reached, 0);
  ASSERT_LT(reached, options.budget);  // so that the choice matters
  EXPECT_TRUE(plan.best.reached());
  EXPECT_EQ(plan.best.f(), least);
  EXPECT_EQ(plan.evaluations[plan.best.index - 1].settings.entry, plan.best.settings.entry);
}

TEST(PlanningExhaustive, BudgetIsSpentExactlyInBatches) {
  Parameters parameters;
  parameters.concurrency = 3;
  const FlatSkin space(parameters.centre);
  AnalyticInsertion evaluator(parameters);
  ExhaustiveOptions options;
  options.budget = 37;
  options.batch_factor = 4;
  int reports = 0;
  const DeformablePlan plan =
      planExhaustive(evaluator, space, staticPlan(parameters), options, [&](const PlanProgress& p) {
        ++reports;
        EXPECT_EQ(p.method, "ex");
        EXPECT_EQ(p.simulations, reports);
      });
  EXPECT_EQ(evaluator.evaluations(), 37);
  EXPECT_EQ(plan.simulations, 37);
  EXPECT_EQ(plan.evaluations.size(), 37u);
  EXPECT_EQ(reports, 37);
  std::vector<std::size_t> sizes;
  for (const auto& batch : evaluator.batches()) sizes.push_back(batch.size());
  EXPECT_EQ(sizes, (std::vector<std::size_t>{1, 12, 12, 12}));
  for (int k = 0; k < 37; ++k) {
    EXPECT_EQ(plan.evaluations[k].index, k + 1);
    EXPECT_EQ(plan.evaluations[k].iteration, k == 0 ? 0 : (k - 1) / 12 + 1);
  }
  EXPECT_EQ(plan.stop_reason, "simulation budget of 37 spent");
}

TEST(PlanningExhaustive, TheSeedDecidesTheSamples) {
  const Parameters parameters;
  const FlatSkin space(parameters.centre);
  ExhaustiveOptions options;
  options.budget = 50;
  options.seed = 7;
  AnalyticInsertion e1(parameters), e2(parameters), e3(parameters);
  const DeformablePlan a = planExhaustive(e1, space, staticPlan(parameters), options);
  const DeformablePlan b = planExhaustive(e2, space, staticPlan(parameters), options);
  analytic::expectSamePlan(a, b);
  options.seed = 8;
  const DeformablePlan c = planExhaustive(e3, space, staticPlan(parameters), options);
  ASSERT_EQ(c.evaluations.size(), a.evaluations.size());
  EXPECT_EQ(c.evaluations[0].settings.entry, a.evaluations[0].settings.entry);  // the initial
  int different = 0;
  for (std::size_t k = 1; k < a.evaluations.size(); ++k)
    different += c.evaluations[k].settings.entry != a.evaluations[k].settings.entry;
  EXPECT_EQ(different, 49);
}

TEST(PlanningExhaustive, ParallelEvaluatorGivesTheSamePlan) {
  Parameters parameters;
  parameters.concurrency = 2;
  const FlatSkin space(parameters.centre);
  AnalyticInsertion sequential(parameters);
  parameters.parallel = true;
  AnalyticInsertion parallel(parameters);
  ExhaustiveOptions options;
  options.budget = 60;
  analytic::expectSamePlan(planExhaustive(sequential, space, staticPlan(parameters), options),
                           planExhaustive(parallel, space, staticPlan(parameters), options));
}

TEST(PlanningExhaustive, FailedSamplesAreRecorded) {
  Parameters parameters;
  // Entries with x < -5 mm fail (a sphere of 1 m centred 1.005 m away).
  parameters.failures.push_back(
      {Vec3(-1.005, 0, 0), 1, Outcome::kFailed, "the solver did not converge"});
  const FlatSkin space(parameters.centre);
  AnalyticInsertion evaluator(parameters);
  ExhaustiveOptions options;
  options.budget = 200;
  DeformablePlan plan;
  ASSERT_NO_THROW(plan = planExhaustive(evaluator, space, staticPlan(parameters), options));
  int failed = 0;
  for (const Evaluation& e : plan.evaluations) {
    if (e.settings.entry.x() < -0.0051) {
      ++failed;
      EXPECT_EQ(e.outcome, Outcome::kFailed);
      EXPECT_EQ(e.f(), 1);
      EXPECT_EQ(e.reason, "the solver did not converge");
    }
  }
  EXPECT_GT(failed, 10);
  EXPECT_EQ(plan.simulations, 200);
  EXPECT_TRUE(plan.best.reached());
}

TEST(PlanningExhaustive, BadBudgetIsAnError) {
  const Parameters parameters;
  const FlatSkin space(parameters.centre);
  AnalyticInsertion evaluator(parameters);
  ExhaustiveOptions options;
  options.budget = 0;
  try {
    planExhaustive(evaluator, space, staticPlan(parameters), options);
    ADD_FAILURE() << "a budget of 0 was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("budget must be >= 1"), std::string::npos)
        << error.what();
  }
  EXPECT_EQ(evaluator.evaluations(), 0);
  options.budget = 1;  // the static plan alone
  const DeformablePlan plan = planExhaustive(evaluator, space, staticPlan(parameters), options);
  EXPECT_EQ(plan.simulations, 1);
  EXPECT_EQ(plan.best.index, 1);
}

}  // namespace
}  // namespace haystack::planning
