// reset() returns exactly to the initial state; instances of one parsed scene stepped on two
// threads at once end bit-identical to a run on one thread.

#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "framework/base_mechanical_state.h"
#include "tests/spring_scenes.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

/// Every position and velocity of every state, as raw doubles (compared bit for bit).
std::vector<double> snapshot(Scene& scene) {
  std::vector<double> out;
  scene.root().forEachComponent([&](Component& c) {
    if (auto* s = dynamic_cast<Vec3State*>(&c)) {
      for (const auto& x : s->x()) out.insert(out.end(), x.data(), x.data() + 3);
      for (const auto& v : s->v()) out.insert(out.end(), v.data(), v.data() + 3);
    }
  });
  out.push_back(scene.time());
  return out;
}

std::vector<std::vector<double>> trajectory(Scene& scene, int steps) {
  std::vector<std::vector<double>> states{snapshot(scene)};
  for (int i = 0; i < steps; ++i) {
    scene.step();
    states.push_back(snapshot(scene));
  }
  return states;
}

class ResetAndInstancesTest : public testing::DiagnosticsTest,
                              public ::testing::WithParamInterface<testing::LinearSolverCase> {};

TEST_P(ResetAndInstancesTest, ResetGivesBitIdenticalReruns) {
  auto scene = load(testing::springBlockScene(4, GetParam().add));
  const auto initial = snapshot(*scene);
  const auto first = trajectory(*scene, 30);
  ASSERT_NE(first.back(), initial) << "the scene must move";
  scene->reset();
  EXPECT_EQ(snapshot(*scene), initial);
  const auto second = trajectory(*scene, 30);
  EXPECT_EQ(first, second) << "bit-identical states at every step";
}

TEST_P(ResetAndInstancesTest, TwoInstancesOnTwoThreadsMatchOneThread) {
  const SceneDescription description =
      testing::springBlockScene(4, GetParam().add).description("block.scn");
  SceneOptions options;
  options.resources = std::make_shared<ResourceCache>();
  auto reference_scene = instantiateScene(description, testing::testFactory(), options);
  const auto reference = trajectory(*reference_scene, 40);

  auto a = instantiateScene(description, testing::testFactory(), options);
  auto b = instantiateScene(description, testing::testFactory(), options);
  std::vector<std::vector<double>> ta, tb;
  std::thread thread_a([&] { ta = trajectory(*a, 40); });
  std::thread thread_b([&] { tb = trajectory(*b, 40); });
  thread_a.join();
  thread_b.join();
  EXPECT_EQ(ta, reference);
  EXPECT_EQ(tb, reference);
}

TEST_P(ResetAndInstancesTest, InstancesDoNotShareMutableState) {
  const SceneDescription description =
      testing::springBlockScene(3, GetParam().add).description("block.scn");
  auto a = instantiateScene(description, testing::testFactory());
  auto b = instantiateScene(description, testing::testFactory());
  const auto initial = snapshot(*b);
  a->step(5);
  EXPECT_EQ(snapshot(*b), initial) << "stepping one instance leaves the other untouched";
}

INSTANTIATE_TEST_SUITE_P(Solvers, ResetAndInstancesTest,
                         ::testing::Values(testing::kDirectSolver, testing::kConvergedCG),
                         [](const auto& solver) { return std::string(solver.param.label); });

}  // namespace
}  // namespace haystack
