// The shipped example scene: an 18 G needle pushed by the controller into a soft block. The
// axial force against depth shows the puncture peak, the drop, then growth from cutting and
// friction; the needle stays straight in a straight insertion. The two-tissue scene: through the
// abdominal wall, then the liver, to the tumour.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "components/constraint/needle_insertion_constraint.h"
#include "components/constraintsolver/generic_constraint_solver.h"
#include "components/controller/needle_insertion_controller.h"
#include "framework/base_mechanical_state.h"
#include "framework/scene_loader.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

using components::GenericConstraintSolver;
using components::InsertionStatus;
using components::NeedleInsertionConstraint;
using components::NeedleInsertionController;

class NeedleInsertionSceneTest : public testing::DiagnosticsTest {};

TEST_F(NeedleInsertionSceneTest, ForceAgainstDepthShowsPunctureCuttingAndFriction) {
  auto scene = loadScene(std::string(HAYSTACK_SCENES_DIR) + "/examples/needle_insertion_block.scn",
                         testing::testFactory());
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

TEST_F(NeedleInsertionSceneTest, ThroughTheWallAndTheLiverToTheTumour) {
  auto scene = loadScene(std::string(HAYSTACK_SCENES_DIR) + "/insertion/needle_wall_liver.scn",
                         testing::testFactory());
  auto* wall =
      dynamic_cast<NeedleInsertionConstraint*>(scene->root().findComponent("wallInsertion"));
  auto* liver =
      dynamic_cast<NeedleInsertionConstraint*>(scene->root().findComponent("liverInsertion"));
  auto& controller = *scene->root().get<NeedleInsertionController>(Search::kDown);
  auto* frames = dynamic_cast<Rigid3State*>(scene->root().findComponent("/Needle/frames"));
  auto* tumour = dynamic_cast<Vec3State*>(scene->root().findComponent("/Liver/Tumour/surface"));
  ASSERT_TRUE(wall && liver && frames && tumour);
  auto centre = [&] {
    Vec3 c = Vec3::Zero();
    for (const Vec3& p : tumour->x()) c += p;
    return Vec3(c / static_cast<double>(tumour->size()));
  };
  const Vec3 centre0 = centre();
  double wall_peak = 0, liver_peak = 0, wall_depth = -1, liver_depth = -1;
  int steps = 0;
  constexpr int kCompared = 120;  // past the wall, in contact with the liver
  std::vector<Rigid3> needle_at;
  std::vector<Vec3> liver_at;
  auto* liver_dofs = dynamic_cast<Vec3State*>(scene->root().findComponent("/Liver/dofs"));
  ASSERT_NE(liver_dofs, nullptr);
  for (; steps < 300 && controller.status() == InsertionStatus::kInserting; ++steps) {
    if (steps == kCompared) {
      needle_at = frames->x();
      liver_at = liver_dofs->x();
    }
    scene->step();
    if (!wall->punctured()) wall_peak = std::max(wall_peak, wall->contactForce());
    if (!liver->punctured()) liver_peak = std::max(liver_peak, liver->contactForce());
    if (wall->punctured() && wall_depth < 0) wall_depth = controller.depth();
    if (liver->punctured() && liver_depth < 0) liver_depth = controller.depth();
  }
  const Vec3 tip = frames->x().back().center;
  std::printf(
      "  %d steps; wall punctured at %.1f mm of travel (peak %.3f N), liver at %.1f mm "
      "(peak %.3f N); tip (%.2f, %.2f, %.2f) mm; tumour moved %.2f mm\n",
      steps, 1e3 * wall_depth, wall_peak, 1e3 * liver_depth, liver_peak, 1e3 * tip.x(),
      1e3 * tip.y(), 1e3 * tip.z(), 1e3 * (centre() - centre0).norm());
  // The wall first, at its puncture force, and the tip came out of it; then the liver.
  ASSERT_TRUE(wall->punctured());
  EXPECT_GT(wall_peak, 0.5) << "the last contact force before the puncture (0.6 N)";
  EXPECT_LE(wall_peak, 0.6);
  EXPECT_TRUE(wall->tipOutside());
  EXPECT_GE(wall->shaftPoints().size(), 3u);
  ASSERT_TRUE(liver->punctured());
  EXPECT_GT(liver_peak, 0.4) << "the last contact force before the puncture (0.5 N)";
  EXPECT_LE(liver_peak, 0.5);
  EXPECT_GT(liver_depth, wall_depth + 0.01) << "the 1 cm gap between the organs";
  EXPECT_GE(liver->shaftPoints().size(), 3u);
  // Ended by going through the tumour, before the maximal depth.
  EXPECT_EQ(controller.status(), InsertionStatus::kLeftTarget);
  EXPECT_TRUE(controller.enteredTarget());
  EXPECT_LT(controller.depth(), 0.1);
  // The needle went in nearly straight (entry at (2.1, 1.7) mm), and the liver was pushed.
  // (Measured 2.2 mm off the entry's vertical; 0.9 mm while the rows took their directions from
  // the free motion's straightened needle, which steered the path back towards straight.)
  EXPECT_LT(std::hypot(tip.x() - 0.0021, tip.y() - 0.0017), 3e-3);
  EXPECT_GT((centre() - centre0).norm(), 5e-3) << "the forces, spread, move the tumour";
  // Every constraint solve converged (the active-set refinement finishes the slow ones).
  EXPECT_EQ(scene->root().get<GenericConstraintSolver>(Search::kDown)->unconvergedSteps(), 0);
  // Reset and rerun: the same trajectory, bit for bit.
  scene->reset();
  EXPECT_FALSE(wall->punctured());
  EXPECT_EQ(controller.status(), InsertionStatus::kInserting);
  for (int k = 0; k < kCompared; ++k) scene->step();
  ASSERT_EQ(needle_at.size(), frames->size());
  for (std::size_t i = 0; i < needle_at.size(); ++i) {
    EXPECT_EQ(frames->x()[i].center, needle_at[i].center) << "frame " << i;
    EXPECT_EQ(frames->x()[i].orientation.coeffs(), needle_at[i].orientation.coeffs());
  }
  EXPECT_TRUE(liver_dofs->x() == liver_at) << "the liver's positions after the rerun";
}

}  // namespace
}  // namespace haystack
