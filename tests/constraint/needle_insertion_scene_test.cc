// The shipped example scene: an 18 G needle pushed by the controller into a soft block. The
// axial force against depth shows the puncture peak, the drop, then growth from cutting and
// friction; the needle stays straight in a straight insertion.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "components/constraint/needle_insertion_constraint.h"
#include "components/controller/needle_insertion_controller.h"
#include "framework/base_mechanical_state.h"
#include "framework/scene_loader.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

using components::InsertionStatus;
using components::NeedleInsertionConstraint;
using components::NeedleInsertionController;

class NeedleInsertionSceneTest : public testing::DiagnosticsTest {};

TEST_F(NeedleInsertionSceneTest, ForceAgainstDepthShowsPunctureCuttingAndFriction) {
  auto scene = loadScene(std::string(HAYSTACK_SCENES_DIR) + "/examples/needle_insertion_block.scn",
                         components::defaultFactory());
  // Gauss-Seidel may stop unconverged on a few steps (redundant lateral rows): reported once.
  expectDiagnostic("Gauss-Seidel stopped unconverged");
  auto& insertion = *scene->root().get<NeedleInsertionConstraint>(Search::kDown);
  auto& controller = *scene->root().get<NeedleInsertionController>(Search::kDown);
  auto* frames = dynamic_cast<Rigid3State*>(scene->root().findComponent("/Needle/frames"));
  ASSERT_NE(frames, nullptr);
  double peak = 0, after_drop = 1e9, final_force = 0;
  int puncture_step = -1;
  std::printf("  %6s %10s %10s %7s\n", "step", "depth mm", "force N", "points");
  for (int step = 0; step < 80 && controller.status() == InsertionStatus::kInserting; ++step) {
    scene->step();
    const double force = insertion.punctured() ? insertion.axialForce() : insertion.contactForce();
    if (step % 5 == 0)
      std::printf("  %6d %10.2f %10.4f %7zu\n", step, controller.depth() * 1e3, force,
                  insertion.shaftPoints().size());
    if (!insertion.punctured()) {
      peak = std::max(peak, force);
    } else {
      if (puncture_step < 0) puncture_step = step;
      if (step <= puncture_step + 5) after_drop = std::min(after_drop, force);
      final_force = force;
    }
  }
  ASSERT_GE(puncture_step, 0) << "the tip punctured the surface";
  EXPECT_NEAR(peak, 0.3, 0.03) << "the contact force rose to the puncture force";
  EXPECT_LT(after_drop, peak) << "then dropped";
  EXPECT_GT(final_force, after_drop) << "and grew again with the shaft points' friction";
  EXPECT_GE(insertion.shaftPoints().size(), 5u);
  EXPECT_EQ(controller.status(), InsertionStatus::kMaximalDepth);
  // Nearly straight: a 17 cm 18 G needle is soft sideways at its tip (3EI/L³ ≈ 3.7 N/m), and the
  // unstructured mesh is not symmetric about the path, so mN of lateral force move the tip by a
  // millimetre or so (measured 1.55 mm). The 0.1 mm straightness check is the structured-block
  // test of needle_insertion_constraint_test.cc.
  const Vec3 tip = frames->x().back().center;
  const double lateral = std::hypot(tip.y() - 0.0203, tip.z() - 0.0197);
  std::printf("  tip %.2f mm off the axis\n", lateral * 1e3);
  EXPECT_LT(lateral, 2.5e-3);
  EXPECT_GT(tip.x(), 0.02) << "2.8 cm of travel past the surface, minus the tissue's give";
}

}  // namespace
}  // namespace haystack
