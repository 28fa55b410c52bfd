// The constraint pipeline end to end: free motion, W from the objects' factorisations, Gauss-
// Seidel, corrective motion. A beam whose tip is held by a Lagrangian constraint moves exactly as
// the same beam with that node fixed.

#include <gtest/gtest.h>

#include <sstream>

#include "components/animationloop/free_motion_animation_loop.h"
#include "components/constraint/bilateral_lagrangian_constraint.h"
#include "components/constraintsolver/generic_constraint_solver.h"
#include "framework/base_mechanical_state.h"
#include "tests/fem_scenes.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

using testing::BoxMesh;

class FreeMotionTest : public testing::DiagnosticsTest {
 protected:
  BoxMesh mesh_{8, 2, 2, 0.16, 0.04, 0.04};

  Index tip() const { return mesh_.node(8, 2, 2); }
  std::string clamped() const {
    std::ostringstream s;
    for (int j = 0; j <= 2; ++j)
      for (int k = 0; k <= 2; ++k) s << mesh_.node(0, j, k) << ' ';
    return s.str();
  }
  /// The beam, with its tip either fixed or held by a constraint to an anchor.
  std::unique_ptr<Scene> beam(bool constrained, const std::string& solvers,
                              const std::string& method = "small") {
    const Vec3 anchor = mesh_.points[tip()];
    std::ostringstream xml;
    xml << "<Node name=\"root\" dt=\"0.02\" gravity=\"0 -9.81 0\">";
    if (constrained)
      xml << "<FreeMotionAnimationLoop/><GenericConstraintSolver name=\"gs\" tolerance=\"1e-12\" "
             "maxIterations=\"50\"/>";
    xml << "<Node name=\"body\"><EulerImplicitSolver rayleighMass=\"1\" "
           "rayleighStiffness=\"0.01\"/>"
        << solvers << "<MeshTopology position=\"" << mesh_.positionsText() << "\" tetrahedra=\""
        << mesh_.tetrahedraText() << "\"/><MechanicalObject name=\"dofs\"/>"
        << "<MeshMatrixMass massDensity=\"1000\" lumping=\"1\"/><FixedConstraint indices=\""
        << clamped() << (constrained ? "" : std::to_string(tip())) << "\"/>"
        << "<TetrahedronFEMForceField method=\"" << method
        << "\" youngModulus=\"30000\" poissonRatio=\"0.45\"/>";
    if (constrained) xml << "<LinearSolverConstraintCorrection/>";
    xml << "</Node>";
    if (constrained)
      xml << "<Node name=\"anchor\"><MechanicalObject name=\"point\" position=\"" << anchor.x()
          << ' ' << anchor.y() << ' ' << anchor.z()
          << "\"/><UncoupledConstraintCorrection compliance=\"0\"/></Node>"
          << "<BilateralLagrangianConstraint name=\"hold\" object1=\"@body/dofs\" "
             "object2=\"@anchor/point\" first_point=\""
          << tip() << "\" second_point=\"0\"/>";
    xml << "</Node>";
    return loadText(xml.str(), "held.scn");
  }
  static const std::vector<Vec3>& x(Scene& s) {
    return dynamic_cast<Vec3State*>(s.root().findComponent("/body/dofs"))->x();
  }
};

TEST_F(FreeMotionTest, AHeldTipMovesAsAFixedOne) {
  auto fixed = beam(false, "<SparseLDLSolver/>");
  auto held = beam(true, "<SparseLDLSolver/>");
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
  auto* hold =
      dynamic_cast<components::BilateralLagrangianConstraint*>(held->root().findComponent("hold"));
  EXPECT_LT(hold->forces()[0].y(), 0.0) << "object2 (the anchor) is pulled down, the beam up";
}

TEST_F(FreeMotionTest, AWarpedFactorIsRefinedToTheDirectAnswer) {
  // W from the rotated factor of the first step, the motion from PCG: the rows do not move by
  // exactly W λ, and the refinement passes close the gap.
  const char* pcg =
      "<PCGLinearSolver iterations=\"100\" tolerance=\"1e-10\" update_step=\"1000\" "
      "preconditioner=\"@warp\"/><WarpPreconditioner name=\"warp\"/><SparseLDLSolver/>";
  auto direct = beam(true, "<SparseLDLSolver/>", "large");
  auto iterative = beam(true, pcg, "large");
  auto loop = [](Scene& s) {
    return dynamic_cast<components::FreeMotionAnimationLoop*>(s.root().get<BaseAnimationLoop>());
  };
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

TEST_F(FreeMotionTest, ResetAndRerunAreBitIdentical) {
  auto held = beam(true, "<SparseLDLSolver/>", "large");
  held->step(15);
  const std::vector<Vec3> first = x(*held);
  held->reset();
  held->step(15);
  for (std::size_t i = 0; i < first.size(); ++i) EXPECT_EQ(x(*held)[i], first[i]);
}

TEST_F(FreeMotionTest, RowsOnAnObjectWithoutACorrectionAreAnError) {
  auto scene = loadText(
      "<Node name=\"root\"><FreeMotionAnimationLoop/><GenericConstraintSolver/>"
      "<Node name=\"a\"><MechanicalObject name=\"p\" position=\"0 0 0\"/></Node>"
      "<Node name=\"b\"><MechanicalObject name=\"q\" position=\"0 0 1\"/>"
      "<UncoupledConstraintCorrection/></Node>"
      "<BilateralLagrangianConstraint object1=\"@a/p\" object2=\"@b/q\" first_point=\"0\" "
      "second_point=\"0\"/></Node>");
  expectDiagnostic("FreeMotionAnimationLoop");
  scene->step();
}

}  // namespace
}  // namespace haystack
