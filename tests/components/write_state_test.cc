// WriteState writes SOFA's text format at SOFA's times.

#include <gtest/gtest.h>

#include "tests/test_support.h"

namespace haystack {
namespace {

class WriteStateTest : public testing::DiagnosticsTest {};

/// Points (1 kg in all) moving at their velocities (m, m/s; no gravity, dt 0.1 s), recorded by a
/// WriteState with `write_state`.
SceneGraphBuilder movingPoints(const std::vector<Vec3>& position, const std::vector<Vec3>& velocity,
                               const SceneAttributes& write_state) {
  SceneGraphBuilder scene;
  scene.root().set("dt", 0.1).set("gravity", Vec3(0, 0, 0));
  scene.root().add("EulerImplicitSolver");
  scene.root().add("CGLinearSolver");
  scene.root().add("MechanicalObject", "dofs").set("position", position).set("velocity", velocity);
  scene.root().add("UniformMass").set("totalMass", 1);
  scene.root().add("WriteState").set(write_state);
  return scene;
}

TEST_F(WriteStateTest, WritesSofasFormatEveryPeriod) {
  const std::string dir = testing::scratchDir("write_state");
  const std::string file = dir + "/out.txt";
  {
    auto scene = load(movingPoints(std::vector<Vec3>{{0, 0, 0}, {1, 2, 3}},
                                   std::vector<Vec3>{{1, 0, 0}, {0, 0, 0}},
                                   {{"filename", file}, {"writeV", 1}, {"period", 0.2}}));
    scene->step(5);
  }
  // Written at the start of steps at t = 0, 0.2, 0.4 (SOFA's AnimateBeginEvent).
  const std::string expected =
      "T= 0\n  X= 0 0 0 1 2 3\n  V= 1 0 0 0 0 0\n"
      "T= 0.2\n  X= 0.2 0 0 1 2 3\n  V= 1 0 0 0 0 0\n"
      "T= 0.4\n  X= 0.4 0 0 1 2 3\n  V= 1 0 0 0 0 0\n";
  EXPECT_EQ(testing::readFile(file), expected);
}

TEST_F(WriteStateTest, WritesAtListedTimesAndRestartsOnReset) {
  const std::string dir = testing::scratchDir("write_state_times");
  const std::string file = dir + "/out.txt";
  auto scene = load(movingPoints(std::vector<Vec3>{{0, 0, 0}}, std::vector<Vec3>{{0, 1, 0}},
                                 {{"filename", file}, {"time", 0.3}}));
  scene->step(6);
  EXPECT_EQ(testing::readFile(file), "T= 0.3\n  X= 0 0.3 0\n");
  scene->reset();
  scene->step(6);
  EXPECT_EQ(testing::readFile(file), "T= 0.3\n  X= 0 0.3 0\n")
      << "a reset run starts the file again";
}

}  // namespace
}  // namespace haystack
