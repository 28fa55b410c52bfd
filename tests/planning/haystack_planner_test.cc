// Haystack (Algorithm 1) on the analytic stand-in: it reaches a target that the static plan
// misses, near the stand-in's known optimum and with fewer simulations than DH; its first
// candidates are the paper's translation and rotation; modify_p's search range; failed and
// infeasible candidates; budgets; determinism under a parallel evaluator.

#include "plugins/planning/haystack_planner.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <iostream>
#include <numbers>
#include <set>
#include <stdexcept>

#include "plugins/planning/downhill_planner.h"
#include "tests/planning/analytic_insertion.h"

namespace haystack::planning {
namespace {

using analytic::AnalyticInsertion;
using analytic::FailureRegion;
using analytic::FlatSkin;
using analytic::Parameters;
using analytic::staticPlan;

Vec3 onSkin(Vec3 p) {
  p.z() = 0;
  return p;
}

TEST(PlanningHaystack, ReachesTheMovingTargetNearItsOptimumWithFewerSimulationsThanDH) {
  const Parameters parameters;
  const FlatSkin space(parameters.centre);
  const InsertionSettings start = staticPlan(parameters);
  // The stand-in's optimum: from the preferred entry with the tip exactly on C_D, f = f0.
  const AnalyticInsertion model(parameters);
  const double optimum = model.simulate(model.onCentre(parameters.preferred_entry)).f();
  ASSERT_NEAR(optimum, parameters.f0, 1e-9);

  AnalyticInsertion evaluator(parameters);

  const DeformablePlan plan = planHaystack(evaluator, space, start, HaystackOptions{});
  EXPECT_EQ(plan.method, "hst");
  EXPECT_EQ(plan.initial.outcome, Outcome::kMissedTarget);  // the static plan misses
  EXPECT_EQ(plan.initial.f(), 1);
  EXPECT_GT(plan.initial.distance_to_centre, parameters.radius);
  EXPECT_TRUE(plan.best.reached());
  EXPECT_LT(plan.best.f() - optimum, 0.01);
  EXPECT_NE(plan.stop_reason.find("target reached"), std::string::npos) << plan.stop_reason;
  EXPECT_EQ(plan.simulations, evaluator.evaluations());
  EXPECT_EQ(plan.simulations, static_cast<int>(plan.evaluations.size()));
  for (int k = 0; k < plan.simulations; ++k) EXPECT_EQ(plan.evaluations[k].index, k + 1);

  AnalyticInsertion dh_evaluator(parameters);
  const DeformablePlan dh = planDownhill(dh_evaluator, space, start, DownhillOptions{});
  EXPECT_TRUE(dh.best.reached());
  EXPECT_LT(plan.simulations, dh.simulations);
  EXPECT_LE(plan.best.f(), dh.best.f());
  std::cout << "HST: " << plan.simulations << " simulations, f " << plan.best.f() << " ("
            << plan.stop_reason << "); DH: " << dh.simulations << " simulations, f " << dh.best.f()
            << "; optimum " << optimum << "\n";
}

TEST(PlanningHaystack, ReachesTheOptimumForTargetsMovedInEveryDirection) {
  for (int direction = 0; direction < 8; ++direction) {
    for (double shift : {0.006, 0.012}) {
      Parameters parameters;
      const double angle = direction * std::numbers::pi / 4;
      parameters.shift = shift * Vec3(std::cos(angle), std::sin(angle), 0);
      const FlatSkin space(parameters.centre);
      AnalyticInsertion evaluator(parameters);
      const DeformablePlan plan = planHaystack(evaluator, space, staticPlan(parameters), {});
      SCOPED_TRACE(::testing::Message() << shift * 1000 << " mm at " << direction * 45 << " deg");
      EXPECT_TRUE(plan.best.reached());
      EXPECT_LT(plan.best.f() - parameters.f0, 0.01);
      EXPECT_LE(plan.simulations, 61);  // iter_max = 30 iterations of two
    }
  }
}

TEST(PlanningHaystack, FirstTrackingCandidatesAreThePapersTranslationAndRotation) {
  const Parameters parameters;
  const FlatSkin space(parameters.centre);
  const InsertionSettings start = staticPlan(parameters);
  AnalyticInsertion evaluator(parameters);
  const DeformablePlan plan = planHaystack(evaluator, space, start, HaystackOptions{});
  ASSERT_GE(plan.evaluations.size(), 3u);
  const Evaluation& initial = plan.evaluations[0];
  const Evaluation& translation = plan.evaluations[1];
  const Evaluation& rotation = plan.evaluations[2];
  EXPECT_EQ(initial.phase, "initial");
  EXPECT_EQ(translation.phase, "tracking");
  EXPECT_EQ(rotation.phase, "tracking");
  EXPECT_EQ(translation.iteration, 1);
  EXPECT_EQ(rotation.iteration, 1);

  // The two candidates of an iteration are simulated in one batch.
  const auto batches = evaluator.batches();
  ASSERT_GE(batches.size(), 2u);
  EXPECT_EQ(batches[0].size(), 1u);
  ASSERT_EQ(batches[1].size(), 2u);
  EXPECT_EQ(batches[1][0].entry, translation.settings.entry);
  EXPECT_EQ(batches[1][1].direction, rotation.settings.direction);
  for (std::size_t b = 1; b < batches.size(); ++b) EXPECT_EQ(batches[b].size(), 2u);

  const Vec3& p = start.entry;
  const Vec3& c = initial.target_centre_after;
  const Vec3& e = initial.closest_on_path;
  // The target lies beyond the tip: E_D is the tip, and the axial miss (along the last
  // segment) deepens both candidates.
  ASSERT_LT((e - initial.tip).norm(), 1e-12);
  const Vec3 t = (initial.needle.end()[-1] - initial.needle.end()[-2]).normalized();
  const double a = (c - e).dot(t);
  EXPECT_GT(a, 0.001);

  // Translation: x_Tr = x + (C_D − E_D) (p = 1) on the skin, the direction kept.
  EXPECT_LT((translation.settings.entry - onSkin(p + (c - e))).norm(), 1e-12);
  EXPECT_EQ(translation.settings.direction, start.direction);
  EXPECT_NEAR(translation.settings.depth,
              space.plannedDepth(translation.settings.entry, start.direction) + a, 1e-12);

  // Rotation: x kept, v turned by the angle E_D P C_D in the plane of E_D − P and C_D − P.
  const Vec3 u1 = (e - p).normalized();
  const Vec3 u2 = (c - p).normalized();
  const double theta = std::acos(u1.dot(u2));
  const Eigen::AngleAxisd turn(theta, u1.cross(u2).normalized());
  ASSERT_LT((turn * u1 - u2).norm(), 1e-12);  // it carries E_D's direction onto C_D's
  EXPECT_EQ(rotation.settings.entry, start.entry);
  EXPECT_LT((rotation.settings.direction - turn * start.direction).norm(), 1e-12);
  EXPECT_NEAR(rotation.settings.depth,
              space.plannedDepth(start.entry, rotation.settings.direction) + a, 1e-12);

  // Both come nearer the target than the static plan.
  EXPECT_LT(translation.distance_to_centre, initial.distance_to_centre);
  EXPECT_LT(rotation.distance_to_centre, initial.distance_to_centre);
}

TEST(PlanningHaystack, SearchRangeFactors) {
  const std::vector<double> factors = searchRangeFactors(HaystackOptions{});
  const std::vector<double> expected = {1.5, 1 / 1.5, 2, 0.5, 3, 1.0 / 3};
  ASSERT_EQ(factors.size(), expected.size());
  for (std::size_t k = 0; k < factors.size(); ++k) EXPECT_DOUBLE_EQ(factors[k], expected[k]);
  HaystackOptions narrow;
  narrow.range_start = 0.25;
  narrow.range_max = 0.25;
  EXPECT_EQ(searchRangeFactors(narrow), (std::vector<double>{1.25, 1 / 1.25}));
}

// Wraps the stand-in and rewrites what it returns: in tracking mode, every candidate after the
// static plan misses by 1 m, except the translations of the batches listed, which miss by
// 1 mm less each time; in refinement mode, the static plan reaches with f = 0.5 and every
// other candidate reaches with f = 0.6.
class Scripted : public CandidateEvaluator {
 public:
  Scripted(AnalyticInsertion& inner, bool refinement, std::set<int> improving = {})
      : inner_(inner), refinement_(refinement), improving_(std::move(improving)) {}
  std::vector<Evaluation> evaluate(const std::vector<InsertionSettings>& candidates) override {
    std::vector<Evaluation> r = inner_.evaluate(candidates);
    const int batch = batch_++;
    for (std::size_t k = 0; k < r.size(); ++k) {
      if (refinement_) {
        r[k].outcome = Outcome::kReachedTarget;
        r[k].terms.total = batch == 0 ? 0.5 : 0.6;
      } else if (batch > 0) {
        r[k].outcome = Outcome::kMissedTarget;
        r[k].terms.total = 1;
        r[k].distance_to_centre = 1;
        if (k == 0 && improving_.count(batch)) r[k].distance_to_centre = 0.001 * (1 - 0.01 * batch);
      }
    }
    return r;
  }

 private:
  AnalyticInsertion& inner_;
  bool refinement_;
  std::set<int> improving_;
  int batch_ = 0;
};

// Checks each iteration's translation against x_Tr = x + p (C_D − E_D) from the accepted
// candidate, with p following p0 · {1, then modify_p's factors after each failure}.
void expectModifyP(const DeformablePlan& plan, double p0, const std::set<int>& improving) {
  const std::vector<double> factors = searchRangeFactors(HaystackOptions{});
  const Evaluation* current = &plan.evaluations[0];
  std::size_t attempt = 0;
  for (std::size_t k = 1; k + 1 < plan.evaluations.size(); k += 2) {
    const int iteration = static_cast<int>(k / 2) + 1;
    const double p = p0 * (attempt == 0 ? 1 : factors[attempt - 1]);
    const Vec3 shift = current->target_centre_after - current->closest_on_path;
    const Evaluation& translation = plan.evaluations[k];
    EXPECT_EQ(translation.iteration, iteration);
    EXPECT_LT((translation.settings.entry - onSkin(current->settings.entry + p * shift)).norm(),
              1e-12)
        << "iteration " << iteration << ", expected p = " << p;
    if (improving.count(iteration)) {
      current = &translation;
      attempt = 0;
    } else {
      ++attempt;
    }
  }
}

TEST(PlanningHaystack, TrackingWidensTheSearchRangeThenGivesUp) {
  const Parameters parameters;
  const FlatSkin space(parameters.centre);
  AnalyticInsertion inner(parameters);
  Scripted evaluator(inner, false);
  const DeformablePlan plan = planHaystack(evaluator, space, staticPlan(parameters), {});
  // p = 1, then the six factors: seven iterations of two candidates.
  EXPECT_EQ(plan.simulations, 1 + 2 * 7);
  expectModifyP(plan, 1, {});
  EXPECT_NE(plan.stop_reason.find("tracking: no candidate nearer the target within the search"),
            std::string::npos)
      << plan.stop_reason;
  EXPECT_NE(plan.stop_reason.find("target not reached"), std::string::npos);
  EXPECT_EQ(plan.best.index, 1);  // nothing came nearer than the static plan
}

TEST(PlanningHaystack, AnImprovementResetsP) {
  const Parameters parameters;
  const FlatSkin space(parameters.centre);
  AnalyticInsertion inner(parameters);
  const std::set<int> improving = {3, 5};
  Scripted evaluator(inner, false, improving);
  const DeformablePlan plan = planHaystack(evaluator, space, staticPlan(parameters), {});
  // Iterations 1, 2 fail, 3 improves (p = 2/3), 4 fails, 5 improves (p = 1.5), then 7 fail.
  EXPECT_EQ(plan.simulations, 1 + 2 * 12);
  expectModifyP(plan, 1, improving);
  EXPECT_EQ(plan.best.index, 1 + 2 * 4 + 1);  // the translation of iteration 5
}

TEST(PlanningHaystack, RefinementWidensTheSearchRangeThenStops) {
  const Parameters parameters;
  const FlatSkin space(parameters.centre);
  AnalyticInsertion inner(parameters);
  Scripted evaluator(inner, true);
  const DeformablePlan plan = planHaystack(evaluator, space, staticPlan(parameters), {});
  EXPECT_EQ(plan.simulations, 1 + 2 * 7);
  for (std::size_t k = 1; k < plan.evaluations.size(); ++k)
    EXPECT_EQ(plan.evaluations[k].phase, "refinement");
  expectModifyP(plan, 0.1, {});
  EXPECT_NE(plan.stop_reason.find("refinement: no improvement of f within the search range"),
            std::string::npos)
      << plan.stop_reason;
  EXPECT_EQ(plan.best.index, 1);
  EXPECT_EQ(plan.best.f(), 0.5);
}

TEST(PlanningHaystack, StaticPlanThatReachesIsRefined) {
  Parameters parameters;
  parameters.shift = Vec3(0.002, 0, 0);
  parameters.bend = 0.2;
  const FlatSkin space(parameters.centre);
  AnalyticInsertion evaluator(parameters);
  const DeformablePlan plan = planHaystack(evaluator, space, staticPlan(parameters), {});
  ASSERT_TRUE(plan.initial.reached());
  ASSERT_GT(plan.simulations, 1);
  for (std::size_t k = 1; k < plan.evaluations.size(); ++k)
    EXPECT_EQ(plan.evaluations[k].phase, "refinement");
  EXPECT_TRUE(plan.best.reached());
  EXPECT_LT(plan.best.f(), plan.initial.f() - 0.05);
}

TEST(PlanningHaystack, FailedCandidateIsRecordedAndTheSearchGoesOn) {
  Parameters parameters;
  const FlatSkin space(parameters.centre);
  const InsertionSettings start = staticPlan(parameters);
  AnalyticInsertion clean(parameters);
  const DeformablePlan reference = planHaystack(clean, space, start, {});
  // The first translation's entry fails.
  parameters.failures.push_back(
      {reference.evaluations[1].settings.entry, 0.001, Outcome::kFailed, "diverged at step 12"});
  AnalyticInsertion evaluator(parameters);
  DeformablePlan plan;
  ASSERT_NO_THROW(plan = planHaystack(evaluator, space, start, {}));
  const Evaluation& failed = plan.evaluations[1];
  EXPECT_EQ(failed.outcome, Outcome::kFailed);
  EXPECT_EQ(failed.f(), 1);
  EXPECT_EQ(failed.reason, "diverged at step 12");
  EXPECT_FALSE(std::isfinite(failed.distance_to_centre));
  EXPECT_TRUE(plan.best.reached());
  EXPECT_LT(plan.best.f(), 0.2);
}

TEST(PlanningHaystack, ObstacleAtTheStaticEntryIsLeft) {
  Parameters parameters;
  parameters.failures.push_back(
      {Vec3::Zero(), 0.003, Outcome::kHitObstacle, "crossed /Ribs/surface"});
  const FlatSkin space(parameters.centre);
  AnalyticInsertion evaluator(parameters);
  const DeformablePlan plan = planHaystack(evaluator, space, staticPlan(parameters), {});
  EXPECT_EQ(plan.initial.outcome, Outcome::kHitObstacle);
  EXPECT_TRUE(plan.best.reached());
  EXPECT_GE(plan.best.settings.entry.norm(), 0.003);
  int obstacles = 0;
  for (const Evaluation& e : plan.evaluations) {
    if (e.settings.entry.norm() < 0.003) {
      ++obstacles;
      EXPECT_EQ(e.outcome, Outcome::kHitObstacle);
      EXPECT_EQ(e.f(), 1);
      EXPECT_EQ(e.reason, "crossed /Ribs/surface");
    }
  }
  EXPECT_GE(obstacles, 2);  // the static plan and at least one rotation
}

TEST(PlanningHaystack, FailedStaticPlanEndsThePlanWithoutThrowing) {
  Parameters parameters;
  parameters.failures.push_back({Vec3::Zero(), 0.001, Outcome::kFailed, "no convergence"});
  const FlatSkin space(parameters.centre);
  AnalyticInsertion evaluator(parameters);
  DeformablePlan plan;
  ASSERT_NO_THROW(plan = planHaystack(evaluator, space, staticPlan(parameters), {}));
  EXPECT_EQ(plan.simulations, 1);
  EXPECT_EQ(plan.best.index, 1);
  EXPECT_EQ(plan.initial.reason, "no convergence");
  EXPECT_NE(plan.stop_reason.find("no path to track"), std::string::npos) << plan.stop_reason;
  EXPECT_NE(plan.stop_reason.find("no convergence"), std::string::npos) << plan.stop_reason;
}

TEST(PlanningHaystack, BudgetsAreHonoured) {
  const Parameters parameters;
  const FlatSkin space(parameters.centre);
  {
    AnalyticInsertion evaluator(parameters);
    HaystackOptions options;
    options.max_simulations = 6;  // the initial one and two iterations
    const DeformablePlan plan = planHaystack(evaluator, space, staticPlan(parameters), options);
    EXPECT_EQ(plan.simulations, 5);
    EXPECT_EQ(evaluator.evaluations(), 5);
    EXPECT_NE(plan.stop_reason.find("simulation budget (6)"), std::string::npos)
        << plan.stop_reason;
  }
  {
    AnalyticInsertion evaluator(parameters);
    HaystackOptions options;
    options.iter_max = 3;
    const DeformablePlan plan = planHaystack(evaluator, space, staticPlan(parameters), options);
    EXPECT_EQ(plan.simulations, 7);
    EXPECT_EQ(plan.evaluations.back().iteration, 3);
    EXPECT_NE(plan.stop_reason.find("iteration limit (3)"), std::string::npos) << plan.stop_reason;
  }
}

TEST(PlanningHaystack, BadOptionsAreRejected) {
  const Parameters parameters;
  const FlatSkin space(parameters.centre);
  AnalyticInsertion evaluator(parameters);
  auto rejects = [&](HaystackOptions options) {
    EXPECT_THROW(planHaystack(evaluator, space, staticPlan(parameters), options),
                 std::invalid_argument);
  };
  HaystackOptions o;
  o.iter_max = 0;
  rejects(o);
  o = {};
  o.max_simulations = 0;
  rejects(o);
  o = {};
  o.p_refinement = 0;
  rejects(o);
  o = {};
  o.range_max = 0.1;  // below range_start
  rejects(o);
  EXPECT_EQ(evaluator.evaluations(), 0);
}

TEST(PlanningHaystack, ProgressIsReportedAfterEverySimulation) {
  const Parameters parameters;
  const FlatSkin space(parameters.centre);
  AnalyticInsertion evaluator(parameters);
  std::vector<PlanProgress> reports;
  std::vector<int> last_index;
  const DeformablePlan plan =
      planHaystack(evaluator, space, staticPlan(parameters), {}, [&](const PlanProgress& progress) {
        reports.push_back(progress);
        last_index.push_back(progress.last ? progress.last->index : -1);
      });
  ASSERT_EQ(static_cast<int>(reports.size()), plan.simulations);
  for (std::size_t k = 0; k < reports.size(); ++k) {
    EXPECT_EQ(reports[k].method, "hst");
    EXPECT_EQ(reports[k].simulations, static_cast<int>(k) + 1);
    EXPECT_EQ(last_index[k], static_cast<int>(k) + 1);
    EXPECT_EQ(reports[k].phase, plan.evaluations[k].phase);
    EXPECT_EQ(reports[k].iteration, plan.evaluations[k].iteration);
    if (k > 0) {
      EXPECT_LE(reports[k].best_f, reports[k - 1].best_f);
    }
  }
  EXPECT_EQ(reports.front().phase, "initial");
  EXPECT_EQ(reports.front().best_f, 1);
  EXPECT_EQ(reports.back().best_f, plan.best.f());
}

TEST(PlanningHaystack, ParallelEvaluatorGivesTheSamePlan) {
  Parameters parameters;
  const FlatSkin space(parameters.centre);
  AnalyticInsertion sequential(parameters);
  parameters.parallel = true;
  parameters.concurrency = 2;
  AnalyticInsertion parallel(parameters);
  const DeformablePlan a = planHaystack(sequential, space, staticPlan(parameters), {});
  const DeformablePlan b = planHaystack(parallel, space, staticPlan(parameters), {});
  analytic::expectSamePlan(a, b);
}

}  // namespace
}  // namespace haystack::planning
