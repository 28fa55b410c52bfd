// The planner end to end on a small real scene where the static plan misses because the target
// moves (tests/data/planning/moving_target: the insertion pushes the tumour 7.8 mm along the
// needle): Haystack's tracking finds a trajectory that reaches the deformed target; the same
// plan on one thread and on two, to the bit; the report's numbers are what a re-run gives.

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "plugins/planning/deformed_evaluation.h"
#include "plugins/planning/haystack_planner.h"
#include "plugins/planning/insertion_simulator.h"
#include "plugins/planning/static_planner.h"
#include "tests/planning/analytic_insertion.h"
#include "tests/test_support.h"

namespace haystack::planning {
namespace {

const std::string kScene =
    std::string(HAYSTACK_TEST_DATA_DIR) + "/planning/moving_target/moving_target.scn";

class MovingTargetPlanTest : public testing::DiagnosticsTest {
 protected:
  void SetUp() override {
    DiagnosticsTest::SetUp();
    // The scene's Gauss-Seidel leaves some steps unconverged (tests/data/planning/README.md).
    expectDiagnostic("Gauss-Seidel stopped unconverged");
  }
};

/// The scene's simulator on `threads` threads, its static environment, and the simulator's
/// results evaluated on that environment.
struct Planner {
  std::unique_ptr<InsertionSimulator> simulator;
  std::unique_ptr<StaticEnvironment> environment;
};

Planner loadPlanner(int threads) {
  Planner p;
  p.simulator = std::make_unique<InsertionSimulator>(parseSceneFile(kScene), testing::testFactory(),
                                                     std::make_shared<ThreadPool>(threads));
  p.environment =
      std::make_unique<StaticEnvironment>(p.simulator->staticGeometry(), p.simulator->parameters());
  const StaticEnvironment& environment = *p.environment;
  p.simulator->setEvaluation(
      [&environment](const SimulatedInsertion& s) { return evaluateDeformed(s, environment); });
  return p;
}

/// A plan of the scene with Haystack on `threads` threads.
struct Plan : Planner {
  StaticPlan static_plan;
  DeformablePlan plan;
};

Plan planOnThreads(int threads) {
  Plan p{loadPlanner(threads), {}, {}};
  p.static_plan = planStatic(*p.environment);
  p.plan =
      planHaystack(*p.simulator, *p.environment, p.static_plan.bestSettings(), HaystackOptions{});
  return p;
}

TEST_F(MovingTargetPlanTest, HaystackReachesTheTargetTheStaticPlanMisses) {
  const Plan p = planOnThreads(2);
  const Evaluation& initial = p.plan.initial;
  // The static plan aims at the static centre; simulated, the target has moved more than its
  // own size along the needle and the tip ends outside it.
  EXPECT_EQ(initial.outcome, Outcome::kMissedTarget) << initial.reason;
  const double motion = (initial.target_centre_after - initial.target_centre_before).norm();
  EXPECT_GT(motion, 0.005) << "the target moves";
  EXPECT_EQ(initial.f(), 1);
  // Tracking then refinement: the best candidate reaches the deformed target, feasibly.
  const Evaluation& best = p.plan.best;
  EXPECT_EQ(best.outcome, Outcome::kReachedTarget) << best.reason;
  EXPECT_LT(best.f(), 1);
  EXPECT_LT(best.distance_to_centre, 0.002);
  EXPECT_GT(best.settings.depth, p.static_plan.bestSettings().depth + 0.003)
      << "it compensates the motion along the needle by going deeper";
  EXPECT_LE(p.plan.simulations, HaystackOptions{}.max_simulations);
  bool tracked = false;
  for (const Evaluation& e : p.plan.evaluations) tracked |= e.phase == "tracking" && e.reached();
  EXPECT_TRUE(tracked) << "the tracking phase reached the target";

  // Re-simulated on a fresh simulator, the planned insertion reaches the target with the same
  // needle and the same deformed target, to the bit.
  InsertionSimulator again(parseSceneFile(kScene), testing::testFactory(),
                           std::make_shared<ThreadPool>(1));
  const Evaluation rerun = evaluateDeformed(again.simulate(best.settings), *p.environment);
  EXPECT_EQ(rerun.outcome, Outcome::kReachedTarget);
  EXPECT_EQ(rerun.f(), best.f());
  ASSERT_EQ(rerun.needle.size(), best.needle.size());
  EXPECT_EQ(std::memcmp(rerun.needle.data(), best.needle.data(), best.needle.size() * sizeof(Vec3)),
            0);
  EXPECT_EQ(rerun.target_centre_after, best.target_centre_after);
}

TEST_F(MovingTargetPlanTest, OneThreadAndTwoGiveTheSamePlanToTheBit) {
  const Plan one = planOnThreads(1);
  const Plan two = planOnThreads(2);
  analytic::expectSamePlan(one.plan, two.plan);
  for (std::size_t k = 0; k < one.plan.evaluations.size() && k < two.plan.evaluations.size(); ++k)
    EXPECT_EQ(one.plan.evaluations[k].tip, two.plan.evaluations[k].tip) << "simulation " << k + 1;
}

TEST_F(MovingTargetPlanTest, ACandidateThatCannotBeSetUpIsAFailureAndTheOthersRun) {
  const Planner planner = loadPlanner(2);
  InsertionSimulator& simulator = *planner.simulator;
  InsertionSettings good = simulator.sceneSettings();
  InsertionSettings bad = good;
  bad.entry.x() = 0.4;  // beyond the guide's entry_x limit (0.25 m)
  expectDiagnostic("joint 'entry_x' = 0.4 m is outside its limits");
  const std::vector<Evaluation> results = simulator.evaluate({bad, good});
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].outcome, Outcome::kFailed);
  EXPECT_EQ(results[0].f(), 1);
  EXPECT_NE(results[0].reason.find("the candidate cannot be set up"), std::string::npos)
      << results[0].reason;
  EXPECT_NE(results[0].reason.find("entry_x"), std::string::npos) << results[0].reason;
  EXPECT_NE(results[1].outcome, Outcome::kFailed) << results[1].reason;
  EXPECT_GT(results[1].steps, 50);
}

class BrokenSimulationTest : public testing::DiagnosticsTest {};

TEST_F(BrokenSimulationTest, ACandidateWhoseSimulationBreaksIsAFailureWithTheMessage) {
  // Tissue a thousand times softer: the needle crushes it within the insertion.
  std::string text = testing::readFile(kScene);
  for (const std::string from : {"youngModulus=\"5000\"", "youngModulus=\"1000\""})
    text.replace(text.find(from), from.size(), "youngModulus=\"1\"");
  // Labelled as a file beside the scene, so that its meshes are found.
  const std::string label = kScene.substr(0, kScene.rfind('/')) + "/soft.scn";
  InsertionSimulator simulator(parseSceneText(text, label), testing::testFactory(),
                               std::make_shared<ThreadPool>(1));
  const StaticEnvironment environment(simulator.staticGeometry(), simulator.parameters());
  simulator.setEvaluation(
      [&environment](const SimulatedInsertion& s) { return evaluateDeformed(s, environment); });
  expectDiagnostic(
      "soft.scn:[0-9]+: error: .*(tetrahedr(on is|a are) inverted|the state explodes)");
  const std::vector<Evaluation> results = simulator.evaluate({simulator.sceneSettings()});
  ASSERT_EQ(results.size(), 1u);
  EXPECT_EQ(results[0].outcome, Outcome::kFailed);
  EXPECT_NE(results[0].reason.find("the simulation failed at step "), std::string::npos)
      << results[0].reason;
  EXPECT_NE(results[0].reason.find("soft.scn:"), std::string::npos) << results[0].reason;
}

TEST_F(MovingTargetPlanTest, TheReportsNumbersAreARerunsAndDoNotDependOnTheThreads) {
  const std::string dir = testing::scratchDir("moving_target_report");
  auto run = [&](int threads) {
    const std::string report = dir + "/report" + std::to_string(threads) + ".json";
    const auto r = testing::runCommand(testing::haystackBinary() + " plan " + kScene +
                                       " --method hst -q --threads " + std::to_string(threads) +
                                       " --report " + report + " 2>&1");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return nlohmann::json::parse(testing::readFile(report));
  };
  const nlohmann::json one = run(1), two = run(2);
  EXPECT_EQ(one.at("deformable").at("evaluations").size(),
            two.at("deformable").at("evaluations").size());
  for (std::size_t k = 0; k < one.at("deformable").at("evaluations").size(); ++k) {
    auto strip = [](nlohmann::json e) {
      e.erase("setup_s");
      e.erase("simulation_s");
      return e;
    };
    EXPECT_EQ(strip(one["deformable"]["evaluations"][k]),
              strip(two["deformable"]["evaluations"][k]))
        << "simulation " << k + 1;
  }
  // The result as reported, simulated again in this process.
  const nlohmann::json& result = one.at("result");
  InsertionSettings s;
  for (int i = 0; i < 3; ++i) {
    s.entry[i] = result["settings"]["entry_m"][i];
    s.direction[i] = result["settings"]["direction"][i];
  }
  s.depth = result["settings"]["depth_m"];
  const Planner planner = loadPlanner(1);
  const Evaluation e = evaluateDeformed(planner.simulator->simulate(s), *planner.environment);
  EXPECT_EQ(std::string(outcomeName(e.outcome)), result["outcome"].get<std::string>());
  EXPECT_EQ(e.f(), result["cost"]["f"].get<double>());
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(e.tip[i], result["tip_m"][i].get<double>());
    EXPECT_EQ(e.target_centre_after[i], result["target_centre_after_m"][i].get<double>());
  }
}

}  // namespace
}  // namespace haystack::planning
