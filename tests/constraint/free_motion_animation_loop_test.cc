// The constraint pipeline end to end: free motion, W from the objects' factorisations, Gauss-
// Seidel, corrective motion. A beam whose tip is held by a Lagrangian constraint moves exactly as
// the same beam with that node fixed.

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "components/animationloop/free_motion_animation_loop.h"
#include "components/constraint/bilateral_lagrangian_constraint.h"
#include "components/constraintsolver/generic_constraint_solver.h"
#include "framework/base_mechanical_state.h"
#include "framework/scene_graph_builder.h"
#include "framework/scene_loader.h"
#include "tests/fem_scenes.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

using testing::BoxMesh;

/// The beam's linear solvers: a direct factorisation, or PCG preconditioned by the factor of
/// the first step, rotated as the elements turn.
void sparseLdl(SceneNodeBuilder& node) { node.add("SparseLDLSolver"); }
void warpedPcg(SceneNodeBuilder& node) {
  node.add("PCGLinearSolver")
      .set("iterations", 100)
      .set("tolerance", 1e-10)
      .set("update_step", 1000)
      .set("preconditioner", "@warp");
  node.add("WarpPreconditioner", "warp");
  node.add("SparseLDLSolver");
}

class FreeMotionTest : public testing::DiagnosticsTest {
 protected:
  BoxMesh mesh_{8, 2, 2, 0.16, 0.04, 0.04};

  Index tip() const { return mesh_.node(8, 2, 2); }
  /// The beam, with its tip either fixed or held by a constraint to an anchor (in a node
  /// "holder", inactive at first with `hold_later`). `solvers` go after the ODE solver;
  /// `correction`: attributes of the beam's LinearSolverConstraintCorrection.
  std::unique_ptr<Scene> beam(bool constrained, const testing::NodeContent& solvers,
                              const std::string& method = "small",
                              const SceneAttributes& correction = {}, bool hold_later = false) {
    SceneGraphBuilder scene;
    SceneNodeBuilder& root = scene.root();
    root.set("dt", 0.02).set("gravity", Vec3(0, -9.81, 0));
    if (constrained) {
      root.add("FreeMotionAnimationLoop");
      root.add("GenericConstraintSolver", "gs").set("tolerance", 1e-12).set("maxIterations", 50);
    }
    SceneNodeBuilder& body = root.child("body");
    body.add("EulerImplicitSolver").set("rayleighMass", 1).set("rayleighStiffness", 0.01);
    solvers(body);
    body.add("MeshTopology").set("position", mesh_.points).set("tetrahedra", mesh_.tetrahedra);
    body.add("MechanicalObject", "dofs");
    body.add("MeshMatrixMass").set("massDensity", 1000).set("lumping", true);
    std::vector<Index> fixed = mesh_.face(0);  // the clamp
    if (!constrained) fixed.push_back(tip());
    body.add("FixedConstraint").set("indices", fixed);
    body.add("TetrahedronFEMForceField")
        .set("method", method)
        .set("youngModulus", 30000)
        .set("poissonRatio", 0.45);
    if (constrained) {
      body.add("LinearSolverConstraintCorrection").set(correction);
      SceneNodeBuilder& anchor = root.child("anchor");
      anchor.add("MechanicalObject", "point").set("position", mesh_.points[tip()]);
      anchor.add("UncoupledConstraintCorrection").set("compliance", 0);
      SceneNodeBuilder& holder = root.child("holder");
      holder.set("activated", !hold_later);
      holder.add("BilateralLagrangianConstraint", "hold")
          .set("object1", "@../body/dofs")
          .set("object2", "@../anchor/point")
          .set("first_point", tip())
          .set("second_point", 0);
    }
    return load(scene, "held.scn");
  }
  static const std::vector<Vec3>& x(Scene& s) {
    return dynamic_cast<Vec3State*>(s.root().findComponent("/body/dofs"))->x();
  }
};

TEST_F(FreeMotionTest, AHeldTipMovesAsAFixedOne) {
  auto fixed = beam(false, sparseLdl);
  auto held = beam(true, sparseLdl);
  auto* gs = dynamic_cast<components::GenericConstraintSolver*>(held->root().findComponent("gs"));
  ASSERT_NE(gs, nullptr);
  for (int step = 0; step < 30; ++step) {
    fixed->step();
    held->step();
    EXPECT_TRUE(gs->lastResult().converged);
    EXPECT_LE(gs->lastResult().iterations, 2) << "one bilateral block: exact in one sweep";
  }
  double motion = 0, difference = 0;
  for (std::size_t i = 0; i < x(*fixed).size(); ++i) {
    motion = std::max(motion, (x(*fixed)[i] - mesh_.points[i]).norm());
    difference = std::max(difference, (x(*fixed)[i] - x(*held)[i]).norm());
  }
  EXPECT_GT(motion, 1e-3) << "the beam sags between its clamp and its held tip";
  EXPECT_LT(difference, 1e-9 * motion);
  EXPECT_LT((x(*held)[tip()] - mesh_.points[tip()]).norm(), 1e-12);
  // The force holding the tip carries part of the weight: upwards on the beam.
  auto* hold = dynamic_cast<components::BilateralLagrangianConstraint*>(
      held->root().findComponent("holder/hold"));
  EXPECT_LT(hold->forces()[0].y(), 0.0) << "object2 (the anchor) is pulled down, the beam up";
}

components::FreeMotionAnimationLoop* animationLoop(Scene& s) {
  return dynamic_cast<components::FreeMotionAnimationLoop*>(s.root().get<BaseAnimationLoop>());
}

TEST_F(FreeMotionTest, AWarpedFactorIsRefinedToTheDirectAnswer) {
  // W from the rotated factor of the first step, the motion from PCG: the rows do not move by
  // exactly W λ, and the refinement passes close the gap (solverRows="0": no solve per row).
  auto direct = beam(true, sparseLdl, "large");
  auto iterative = beam(true, warpedPcg, "large", {{"solverRows", 0}});
  auto loop = animationLoop;
  int refinements = 0;
  for (int step = 0; step < 20; ++step) {
    direct->step();
    iterative->step();
    EXPECT_EQ(loop(*direct)->lastRefinements(), 0) << "an exact W needs none";
    EXPECT_LE(loop(*iterative)->lastRefinements(), 3);
    refinements += loop(*iterative)->lastRefinements();
    EXPECT_LT((x(*iterative)[tip()] - mesh_.points[tip()]).norm(), 1e-7) << "step " << step;
  }
  EXPECT_GT(refinements, 10) << "the stale factor's W is not exact";
  double motion = 0, difference = 0;
  for (std::size_t i = 0; i < x(*direct).size(); ++i) {
    motion = std::max(motion, (x(*direct)[i] - mesh_.points[i]).norm());
    difference = std::max(difference, (x(*direct)[i] - x(*iterative)[i]).norm());
  }
  EXPECT_LT(difference, 1e-3 * motion);
}

TEST_F(FreeMotionTest, SolvingPerRowGivesTheDirectAnswerWithoutRefinement) {
  // The 3 rows of the held tip, solved one by one with PCG: W becomes what the rows move by.
  // In the first step that happens after the correction (one refinement pass at most), then,
  // the rows having carried a force, before the constraint solve: no pass at all. The answer is
  // the direct one to PCG's tolerance.
  auto direct = beam(true, sparseLdl, "large");
  auto iterative = beam(true, warpedPcg, "large");
  auto refined = beam(true, warpedPcg, "large", {{"solverRows", 0}});
  int refined_passes = 0;
  for (int step = 0; step < 20; ++step) {
    direct->step();
    iterative->step();
    refined->step();
    EXPECT_LE(animationLoop(*iterative)->lastRefinements(), step == 0 ? 1 : 0) << "step " << step;
    refined_passes += animationLoop(*refined)->lastRefinements();
    EXPECT_LT((x(*iterative)[tip()] - mesh_.points[tip()]).norm(), 1e-9) << "step " << step;
  }
  EXPECT_GT(refined_passes, 10) << "the stale factor's W needs them";
  const auto phases = iterative->timing().entries();
  ASSERT_TRUE(phases.count("constraint correction: solve per row"));
  EXPECT_EQ(phases.at("constraint correction: solve per row").calls, 20) << "once per step";
  double motion = 0, per_row = 0, by_refinement = 0;
  for (std::size_t i = 0; i < x(*direct).size(); ++i) {
    motion = std::max(motion, (x(*direct)[i] - mesh_.points[i]).norm());
    per_row = std::max(per_row, (x(*direct)[i] - x(*iterative)[i]).norm());
    by_refinement = std::max(by_refinement, (x(*direct)[i] - x(*refined)[i]).norm());
  }
  std::printf(
      "  largest distance from the direct answer: %.3g m per row, %.3g m by refinement "
      "passes (motion %.3g m)\n",
      per_row, by_refinement, motion);
  EXPECT_LT(per_row, 1e-9 * motion);
  EXPECT_LT(per_row, by_refinement);
}

TEST_F(FreeMotionTest, RowsThatStartCarryingAForceAreSolvedPerRowAfterTheCorrection) {
  // The beam sags freely for 5 steps, then its tip is held: in that step the rows had no force
  // before, W comes from the stale warped factor, the correction solves per row and W is
  // replaced (improveCompliance) for one refinement pass that ends exact.
  auto iterative = beam(true, warpedPcg, "large", {}, true);
  iterative->step(5);
  static_cast<Data<bool>*>(iterative->root().findNode("holder")->findField("activated"))
      ->setValue(true);
  for (int step = 0; step < 5; ++step) {
    iterative->step();
    EXPECT_EQ(animationLoop(*iterative)->lastRefinements(), step == 0 ? 1 : 0) << "step " << step;
    EXPECT_LT((x(*iterative)[tip()] - mesh_.points[tip()]).norm(), 1e-9) << "step " << step;
  }
}

TEST_F(FreeMotionTest, ObjectsWithoutForceOnTheirRowsSolveNothing) {
  // The needle starts 2 mm before the block: for the first steps the puncture row is there (W is
  // built), its force is 0, and neither object is corrected.
  auto scene = loadScene(std::string(HAYSTACK_SCENES_DIR) + "/examples/needle_insertion_block.scn",
                         testing::testFactory());
  auto* tissue = dynamic_cast<Vec3State*>(scene->root().findComponent("/Tissue/dofs"));
  ASSERT_NE(tissue, nullptr);
  const std::vector<Vec3> rest = tissue->x();
  scene->step(3);
  const auto phases = scene->timing().entries();
  ASSERT_TRUE(phases.count("constraint correction: W"));
  EXPECT_EQ(phases.at("constraint correction: W").calls, 6) << "two objects, three steps";
  EXPECT_FALSE(phases.count("constraint correction: motion"));
  EXPECT_EQ(tissue->x(), rest) << "untouched and unloaded: exactly at rest";
}

TEST_F(FreeMotionTest, ResetAndRerunAreBitIdentical) {
  struct Solvers {
    const char* name;
    testing::NodeContent add;
  };
  for (const Solvers& solvers :
       {Solvers{"SparseLDLSolver", sparseLdl}, {"warped PCG", warpedPcg}}) {
    auto held = beam(true, solvers.add, "large");
    held->step(15);
    const std::vector<Vec3> first = x(*held);
    held->reset();
    held->step(15);
    for (std::size_t i = 0; i < first.size(); ++i) EXPECT_EQ(x(*held)[i], first[i]) << solvers.name;
  }
}

TEST_F(FreeMotionTest, ParallelObjectsGiveTheSequentialRunBitForBit) {
  // The block insertion example (a needle and a tissue, each with its solver and correction),
  // with and without parallelODESolving: the same positions, bit for bit, through the contact,
  // the puncture and the cutting.
  const std::string path =
      std::string(HAYSTACK_SCENES_DIR) + "/examples/needle_insertion_block.scn";
  auto sequential = loadScene(path, testing::testFactory());
  SceneOptions threaded;
  threaded.pool = std::make_shared<ThreadPool>(2);
  auto parallel = loadScene(path, testing::testFactory(), threaded);
  auto* loop = parallel->root().get<components::FreeMotionAnimationLoop>();
  ASSERT_NE(loop, nullptr);
  static_cast<Data<bool>*>(loop->findField("parallelODESolving"))->setValue(true);
  // Gauss-Seidel may stop unconverged on a few steps of this scene: reported once per scene.
  expectDiagnostic("Gauss-Seidel stopped unconverged");
  auto state = [](Scene& scene, const char* component) {
    return dynamic_cast<BaseMechanicalState*>(scene.root().findComponent(component))->points();
  };
  for (int block = 0; block < 8; ++block) {
    sequential->step(10);
    parallel->step(10);
    EXPECT_EQ(state(*parallel, "/Tissue/dofs"), state(*sequential, "/Tissue/dofs"))
        << "after " << 10 * (block + 1) << " steps";
    EXPECT_EQ(state(*parallel, "/Needle/frames"), state(*sequential, "/Needle/frames"));
    EXPECT_EQ(loop->lastParallelTasks(), 2) << "the needle and the tissue side by side";
  }
  const auto phases = parallel->timing().entries();
  EXPECT_GT(phases.at("constraint correction: motion").calls, 0) << "the objects were corrected";
}

}  // namespace
}  // namespace haystack
