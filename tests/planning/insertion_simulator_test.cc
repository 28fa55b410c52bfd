// The simulator behind the deformable planners, on a small real scene
// (tests/data/planning/moving_target): candidates run on reused scene instances give what a
// fresh instance gives, to the bit.

#include "plugins/planning/insertion_simulator.h"

#include <gtest/gtest.h>

#include <cstring>

#include "components/controller/urdf_needle_guide.h"
#include "framework/base_mechanical_state.h"
#include "framework/scene.h"
#include "tests/test_support.h"

namespace haystack::planning {
namespace {

const std::string kScene =
    std::string(HAYSTACK_TEST_DATA_DIR) + "/planning/moving_target/moving_target.scn";

class InsertionSimulatorTest : public testing::DiagnosticsTest {};

/// The first object of `b` whose points differ from `a`'s in some bit, "" when none.
std::string firstDifference(const ModelSnapshot& a, const ModelSnapshot& b) {
  if (a.objects.size() != b.objects.size()) return "(object count)";
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    const auto& p = a.objects[i].points;
    const auto& q = b.objects[i].points;
    if (p.size() != q.size() || std::memcmp(p.data(), q.data(), p.size() * sizeof(Vec3)) != 0) {
      double most = 0;
      for (std::size_t k = 0; k < std::min(p.size(), q.size()); ++k)
        most = std::max(most, (p[k] - q[k]).norm());
      return a.objects[i].path + " (up to " + std::to_string(most) + " m)";
    }
  }
  return "";
}

TEST_F(InsertionSimulatorTest, AReusedInstanceGivesWhatAFreshOneGivesToTheBit) {
  // The scene's Gauss-Seidel leaves some steps unconverged (tests/data/planning/README.md).
  expectDiagnostic("Gauss-Seidel stopped unconverged");
  const SceneDescription description = parseSceneFile(kScene);
  InsertionSimulator fresh(description, testing::testFactory(), std::make_shared<ThreadPool>(1));
  InsertionSettings x = fresh.sceneSettings();
  x.depth += 0.005;
  InsertionSettings y = x;
  y.entry += Vec3(0.004, -0.003, 0);
  y.direction = directionFromAngles({0.7, 0.15});
  ModelSnapshot first;
  const SimulatedInsertion a = fresh.simulate(x, &first);
  ASSERT_EQ(a.failure, "");

  InsertionSimulator reused(description, testing::testFactory(), std::make_shared<ThreadPool>(1));
  ASSERT_EQ(reused.simulate(y).failure, "");
  ModelSnapshot second;
  const SimulatedInsertion b = reused.simulate(x, &second);
  EXPECT_EQ(b.steps, a.steps);
  EXPECT_EQ(firstDifference(first, second), "");
  EXPECT_EQ(std::memcmp(a.needle.data(), b.needle.data(), a.needle.size() * sizeof(Vec3)), 0);
}

TEST_F(InsertionSimulatorTest, ReinitialisingOtherComponentsLeavesTheMappedPointsAsTheyWere) {
  // The tumour is mapped on the liver: editing the needle's guide (a targeted reinit, then every
  // bwdInit) must not bind the mapping again from its mapped points (which would move them by a
  // rounding error at each edit: the instance would remember its history).
  auto scene = loadScene(kScene, testing::testFactory());
  auto tumour = [&] {
    return dynamic_cast<BaseMechanicalState&>(*scene->root().findComponent("/Liver/Tumour/surface"))
        .points();
  };
  const std::vector<Vec3> initial = tumour();
  auto& guide = scene->component<components::URDFNeedleGuide>("/Needle/guide");
  for (int k = 0; k < 5; ++k) {
    guide.setJointValue("tilt", 0.01 * k);
    scene->reset();
    scene->reinit({&guide});
    const std::vector<Vec3> now = tumour();
    ASSERT_EQ(std::memcmp(now.data(), initial.data(), now.size() * sizeof(Vec3)), 0)
        << "after " << k + 1 << " edits";
  }
}

}  // namespace
}  // namespace haystack::planning
