// DH on the analytic stand-in: the first simplex is the static plan's chart point and its
// half-range steps, one simulation per evaluation of f, all of them recorded; it stops by NLopt's
// f tolerance or the budget; the penalties that keep a simplex of misses moving.

#include "plugins/planning/downhill_planner.h"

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

TEST(PlanningDownhill, ReachesTheTargetAndStopsByTheFTolerance) {
  const Parameters parameters;
  const FlatSkin space(parameters.centre);
  AnalyticInsertion evaluator(parameters);
  int reports = 0;
  const DeformablePlan plan =
      planDownhill(evaluator, space, staticPlan(parameters), {}, [&](const PlanProgress& p) {
        ++reports;
        EXPECT_EQ(p.method, "dh");
        EXPECT_EQ(p.simulations, reports);
      });
  EXPECT_EQ(plan.method, "dh");
  EXPECT_FALSE(plan.initial.reached());
  EXPECT_TRUE(plan.best.reached());
  EXPECT_EQ(plan.stop_reason.rfind("f tolerance", 0), 0u) << plan.stop_reason;
  EXPECT_LT(plan.simulations, DownhillOptions{}.max_simulations);
  // Every simulation is recorded, one per evaluation of f.
  EXPECT_EQ(plan.simulations, evaluator.evaluations());
  EXPECT_EQ(reports, plan.simulations);
  ASSERT_EQ(static_cast<int>(plan.evaluations.size()), plan.simulations);
  for (const auto& batch : evaluator.batches()) EXPECT_EQ(batch.size(), 1u);
  EXPECT_EQ(plan.evaluations[0].phase, "initial");
  for (int k = 1; k < plan.simulations; ++k) {
    EXPECT_EQ(plan.evaluations[k].index, k + 1);
    EXPECT_EQ(plan.evaluations[k].phase, "simplex");
    EXPECT_EQ(plan.evaluations[k].iteration, k);
  }
  // The best is the least f recorded.
  double least = 1;
  for (const Evaluation& e : plan.evaluations) least = std::min(least, e.f());
  EXPECT_EQ(plan.best.f(), least);
}

TEST(PlanningDownhill, FirstSimplexIsTheStaticPlanAndHalfTheEXRanges) {
  const Parameters parameters;
  const FlatSkin space(parameters.centre);
  const InsertionSettings start = staticPlan(parameters);
  AnalyticInsertion evaluator(parameters);
  const DeformablePlan plan = planDownhill(evaluator, space, start, {});
  ASSERT_GE(plan.evaluations.size(), 6u);
  const Evaluation& initial = plan.evaluations[0];
  const double a0 = (initial.target_centre_after - initial.closest_on_path)
                        .dot((initial.needle.end()[-1] - initial.needle.end()[-2]).normalized());
  const double dx = 2 * (initial.target_centre_after - initial.target_centre_before).norm() / 2;
  const Vec3 p = start.entry;
  const double theta = std::acos((initial.closest_on_path - p)
                                     .normalized()
                                     .dot((initial.target_centre_after - p).normalized()));
  const double turn = 2 * theta / 2;
  // x0 = 0: the static plan's entry and direction at the depth offset a0.
  const InsertionSettings& s0 = plan.evaluations[1].settings;
  EXPECT_EQ(s0.entry, start.entry);
  EXPECT_LT((s0.direction - start.direction).norm(), 1e-15);
  EXPECT_NEAR(s0.depth, start.depth + a0, 1e-12);
  // Vertex i is x + step_i e_i with steps (dx, dx, turn, turn) for (u, w, α, β); NLopt builds it
  // around the best point so far (nldrmd.c copies every improvement into x before the next
  // vertex), not around x0 alone.
  const double steps[4] = {dx, dx, turn, turn};
  double x[4] = {0, 0, 0, 0};
  double best = downhillObjective(plan.evaluations[1], DownhillOptions{}.miss_scale);
  int moved = 0;
  for (int i = 0; i < 4; ++i) {
    double vertex[4] = {x[0], x[1], x[2], x[3]};
    vertex[i] += steps[i];
    const Evaluation& e = plan.evaluations[2 + i];
    // On the skin z = 0 with v_S = −z, the chart is entry = (u, w, 0), v = R_y(β) R_x(α) v_S.
    EXPECT_LT((e.settings.entry - Vec3(vertex[0], vertex[1], 0)).norm(), 1e-15) << "vertex " << i;
    const Vec3 v = Eigen::AngleAxisd(vertex[3], Vec3::UnitY()) *
                   (Eigen::AngleAxisd(vertex[2], Vec3::UnitX()) * start.direction);
    EXPECT_LT((e.settings.direction - v).norm(), 1e-15) << "vertex " << i;
    EXPECT_NEAR(e.settings.depth, space.plannedDepth(e.settings.entry, e.settings.direction) + a0,
                1e-12);
    const double phi = downhillObjective(e, DownhillOptions{}.miss_scale);
    if (phi <= best) {
      best = phi;
      std::copy(vertex, vertex + 4, x);
      ++moved;
    }
  }
  EXPECT_GE(moved, 1);  // here the step in u comes nearer the target: the quirk shows
}

TEST(PlanningDownhill, StopsAtTheBudget) {
  const Parameters parameters;
  const FlatSkin space(parameters.centre);
  AnalyticInsertion evaluator(parameters);
  DownhillOptions options;
  options.max_simulations = 12;
  const DeformablePlan plan = planDownhill(evaluator, space, staticPlan(parameters), options);
  EXPECT_EQ(plan.simulations, 12);
  EXPECT_EQ(evaluator.evaluations(), 12);
  EXPECT_EQ(plan.stop_reason, "simulation budget (12)");
}

TEST(PlanningDownhill, PenaltiesOrderTheOutcomes) {
  Evaluation reached;
  reached.outcome = Outcome::kReachedTarget;
  reached.terms.total = 0.4;
  reached.needle = {Vec3::Zero(), -Vec3::UnitZ()};
  reached.distance_to_centre = 0.001;
  Evaluation near_miss = reached, far_miss = reached, obstacle = reached, failed;
  near_miss.outcome = far_miss.outcome = Outcome::kMissedTarget;
  near_miss.terms.total = far_miss.terms.total = 1;
  near_miss.distance_to_centre = 0.006;
  far_miss.distance_to_centre = 0.02;
  obstacle.outcome = Outcome::kHitObstacle;
  obstacle.terms.total = 1;
  obstacle.distance_to_centre = 0.0001;
  failed.outcome = Outcome::kFailed;
  const double scale = 0.01;
  EXPECT_EQ(downhillObjective(reached, scale), 0.4);
  EXPECT_DOUBLE_EQ(downhillObjective(near_miss, scale), 1 + 0.006 / 0.016);
  EXPECT_LT(downhillObjective(near_miss, scale), downhillObjective(far_miss, scale));
  EXPECT_LT(downhillObjective(far_miss, scale), 2);
  EXPECT_GT(downhillObjective(obstacle, scale), 2);
  EXPECT_LT(downhillObjective(obstacle, scale), 3);
  EXPECT_EQ(downhillObjective(failed, scale), 3);
}

TEST(PlanningDownhill, FailedCandidatesAreRecordedAndTheSearchGoesOn) {
  Parameters parameters;
  // Entries with x > 6 mm fail: the simplex's first step in u (8.6 mm) among them.
  parameters.failures.push_back({Vec3(1.006, 0, 0), 1, Outcome::kFailed, "diverged"});
  const FlatSkin space(parameters.centre);
  AnalyticInsertion evaluator(parameters);
  DeformablePlan plan;
  ASSERT_NO_THROW(plan = planDownhill(evaluator, space, staticPlan(parameters), {}));
  EXPECT_EQ(plan.evaluations[2].outcome, Outcome::kFailed);
  EXPECT_EQ(plan.evaluations[2].f(), 1);
  EXPECT_EQ(plan.evaluations[2].reason, "diverged");
  EXPECT_TRUE(plan.best.reached());
  EXPECT_LE(plan.best.settings.entry.x(), 0.006);
}

TEST(PlanningDownhill, ParallelEvaluatorGivesTheSamePlan) {
  Parameters parameters;
  parameters.concurrency = 2;
  const FlatSkin space(parameters.centre);
  AnalyticInsertion sequential(parameters);
  parameters.parallel = true;
  AnalyticInsertion parallel(parameters);
  analytic::expectSamePlan(planDownhill(sequential, space, staticPlan(parameters), {}),
                           planDownhill(parallel, space, staticPlan(parameters), {}));
}

TEST(PlanningDownhill, BadOptionsAreRejected) {
  const Parameters parameters;
  const FlatSkin space(parameters.centre);
  AnalyticInsertion evaluator(parameters);
  DownhillOptions options;
  options.max_simulations = 1;
  EXPECT_THROW(planDownhill(evaluator, space, staticPlan(parameters), options),
               std::invalid_argument);
  options = {};
  options.miss_scale = 0;
  EXPECT_THROW(planDownhill(evaluator, space, staticPlan(parameters), options),
               std::invalid_argument);
  EXPECT_EQ(evaluator.evaluations(), 0);
}

// An evaluator that throws on its third call: the error reaches the caller (not swallowed by
// NLopt's C callback), and no simulation is started after it.
class Throwing : public CandidateEvaluator {
 public:
  explicit Throwing(AnalyticInsertion& inner) : inner_(inner) {}
  std::vector<Evaluation> evaluate(const std::vector<InsertionSettings>& c) override {
    if (++calls_ == 3) throw std::runtime_error("scene instance lost");
    return inner_.evaluate(c);
  }
  int calls_ = 0;

 private:
  AnalyticInsertion& inner_;
};

TEST(PlanningDownhill, EvaluatorErrorsPropagate) {
  const Parameters parameters;
  const FlatSkin space(parameters.centre);
  AnalyticInsertion inner(parameters);
  Throwing evaluator(inner);
  EXPECT_THROW(planDownhill(evaluator, space, staticPlan(parameters), {}), std::runtime_error);
  EXPECT_EQ(evaluator.calls_, 3);
  EXPECT_EQ(inner.evaluations(), 2);
}

}  // namespace
}  // namespace haystack::planning
